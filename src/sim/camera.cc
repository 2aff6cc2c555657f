#include "sim/camera.h"

#include "core/units.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "sim/twin.h"

namespace mearm::sim {

vision::PinholeCamera CameraFromModel(const mjModel* model, const mjData* data, const std::string& camera,
                                      int width_px, int height_px) {
  const int id = mj_name2id(model, mjOBJ_CAMERA, camera.c_str());
  if (id < 0) throw SimError("the scene has no camera '" + camera + "'");
  const mjtNum* p = data->cam_xpos + 3 * id;
  const mjtNum* R = data->cam_xmat + 9 * id;  // MuJoCo camera: x right, y up, looks along −z
  vision::PinholeCamera c = vision::OverheadCamera(Eigen::Vector3d(MToCm(p[0]), MToCm(p[1]), MToCm(p[2])), model->cam_fovy[id],
                                                   width_px, height_px);
  Eigen::Matrix3d R_BM;
  R_BM << R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8];
  c.X_BC.linear() = R_BM * Eigen::Vector3d(1, -1, -1).asDiagonal();
  return c;
}

}  // namespace mearm::sim

namespace mearm::sim {

namespace {

int WorldCamera(const mjModel* model, const std::string& camera) {
  const int id = mj_name2id(model, mjOBJ_CAMERA, camera.c_str());
  if (id < 0) throw SimError("the scene has no camera '" + camera + "'");
  if (model->cam_bodyid[id] != 0 || model->cam_mode[id] != mjCAMLIGHT_FIXED) {
    throw SimError("camera '" + camera + "' moves with a body: only a camera fixed to the world has a mount");
  }
  return id;
}

Eigen::Matrix3d MountRotation(const CameraMount& m) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  return (AngleAxisd(DegToRad(m.yaw_deg), Vector3d::UnitZ()) * AngleAxisd(DegToRad(m.tilt_deg), Vector3d::UnitX()) *
          AngleAxisd(DegToRad(m.roll_deg), Vector3d::UnitY()))
      .toRotationMatrix();
}

}  // namespace

void CameraMount::Validate() const {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
  };
  for (double v : position_cm) require(std::isfinite(v), "position_cm must be finite numbers (cm)");
  require(position_cm[2] > 0, "position_cm: z = " + std::to_string(position_cm[2]) +
                                  " cm puts the camera at or below the table (z = 0): give its height above it");
  require(std::isfinite(fovy_deg) && fovy_deg > 0 && fovy_deg < 180, "fovy_deg must be in (0, 180) degrees");
  require(std::isfinite(yaw_deg) && std::abs(yaw_deg) <= 360, "yaw_deg must be in [-360, 360] degrees");
  require(std::isfinite(tilt_deg) && std::abs(tilt_deg) < 90, "tilt_deg must be in (-90, 90) degrees: the camera looks down");
  require(std::isfinite(roll_deg) && std::abs(roll_deg) < 90, "roll_deg must be in (-90, 90) degrees: the camera looks down");
}

CameraMount MountOf(const mjModel* model, const std::string& camera) {
  const int id = WorldCamera(model, camera);
  mjtNum R[9];
  mju_quat2Mat(R, model->cam_quat + 4 * id);  // row-major; R = Rz(yaw) Rx(tilt) Ry(roll)
  CameraMount m;
  for (int i = 0; i < 3; ++i) m.position_cm[static_cast<std::size_t>(i)] = MToCm(model->cam_pos[3 * id + i]);
  m.fovy_deg = model->cam_fovy[id];
  m.tilt_deg = RadToDeg(std::asin(std::clamp(R[7], -1.0, 1.0)));
  m.roll_deg = RadToDeg(std::atan2(-R[6], R[8]));
  m.yaw_deg = RadToDeg(std::atan2(-R[1], R[4]));
  return m;
}

void SetMount(const CameraMount& mount, const std::string& camera, Twin* twin) {
  try {
    mount.Validate();
  } catch (const std::invalid_argument& e) {
    throw SimError("camera mount: " + std::string(e.what()));
  }
  mjModel* m = twin->mutable_model();
  const int id = WorldCamera(m, camera);
  const Eigen::Matrix3d R = MountRotation(mount);
  const Eigen::Quaterniond q(R);
  const mjtNum quat[4] = {q.w(), q.x(), q.y(), q.z()};
  for (int i = 0; i < 3; ++i) {
    m->cam_pos[3 * id + i] = m->cam_pos0[3 * id + i] = CmToM(mount.position_cm[static_cast<std::size_t>(i)]);
    for (int j = 0; j < 3; ++j) m->cam_mat0[9 * id + 3 * i + j] = R(i, j);
  }
  std::copy(quat, quat + 4, m->cam_quat + 4 * id);
  m->cam_fovy[id] = mount.fovy_deg;
  mjData* d = twin->data();
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_camlight(m, d);
}

}  // namespace mearm::sim
