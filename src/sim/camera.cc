#include "sim/camera.h"

#include "core/units.h"

#include <cmath>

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
