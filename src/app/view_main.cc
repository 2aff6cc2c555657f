// mearm-view: the twin in a GLFW window, for a machine with a display (or
// under xvfb-run). A separate program from `mearm`, whose offscreen frames go
// through OSMesa: MuJoCo 2.2.2 picks its GL entry points by looking for
// OSMesa before GLX, so one process uses one GL platform.
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>
#include <GLFW/glfw3.h>
#include <mujoco/mujoco.h>
#include <opencv2/imgproc.hpp>

#include "kinematics/arm_model.h"
#include "io/atomic_file.h"
#include "io/output_dir.h"
#include "media/codecs.h"
#include "sim/scene.h"
#include "sim/sim_backend.h"
#include "sim/workspace.h"

namespace {

using namespace mearm;

int Run(int argc, char** argv) {
  CLI::App app{"mearm-view: the MuJoCo twin in a window (needs a display; headless frames: mearm render)", "mearm-view"};
  std::string scene = "paper12", layout, camera = "overhead", screenshot;
  int frames = 0;
  app.add_option("--scene", scene, "Shipped scene name or MJCF file (default paper12)");
  app.add_option("--layout", layout, "A layout JSON instead of a scene");
  app.add_option("--camera", camera, "overhead (default) or free");
  app.add_option("--frames", frames, "Render this many frames, then exit (0: until the window closes)")
      ->check(CLI::Range(0, 1000000));
  app.add_option("--screenshot", screenshot, "With --frames: save the last frame (PNG)");
  bool allow_unsortable = false;
  app.add_flag("--allow-unsortable", allow_unsortable,
               "Show a cell with objects outside the admitted area (each is named on stderr)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "mearm-view: %s (see mearm-view --help)\n", e.what());
    return 2;
  }
  if (!screenshot.empty()) {
    if (frames == 0) {
      std::fprintf(stderr, "mearm-view: --screenshot needs --frames N: the frame to save (the window would never end)\n");
      return 2;
    }
    try {
      io::CheckWritableFile(screenshot, "mearm-view: --screenshot");
    } catch (const io::OutputDirRefused& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 2;
    }
  }
  std::unique_ptr<sim::Twin> twin;
  try {
    twin = layout.empty() ? sim::Twin::LoadFile(sim::ResolveScenePath(scene))
                          : sim::LoadLayoutScene(sim::LoadLayout(layout), layout);
  } catch (const sim::SimError& e) {
    std::fprintf(stderr, "mearm-view: %s\n", e.what());
    return 2;
  }
  // The admitted area (sim/workspace.h), as sort and render check it; a
  // scene without the overhead camera has no view to check against.
  if (mj_name2id(twin->model(), mjOBJ_CAMERA, "overhead") >= 0) {
    const std::string source = layout.empty() ? "--scene " + scene : "--layout " + layout;
    const std::vector<sim::LayoutProblem> problems = sim::FindLayoutProblems(*twin, kinematics::PaperArm(), "overhead");
    if (!problems.empty() && !allow_unsortable) {
      std::fprintf(stderr, "mearm-view: %s\n", sim::NotAdmitted(problems, source, "--allow-unsortable").c_str());
      return 2;
    }
    for (const sim::LayoutProblem& p : problems) {
      std::fprintf(stderr, "mearm-view: outside the admitted area: %s\n", p.ToString().c_str());
    }
  }
  const int cam_id = mj_name2id(twin->model(), mjOBJ_CAMERA, camera.c_str());
  if (camera != "free" && cam_id < 0) {
    std::fprintf(stderr, "mearm-view: the scene has no camera '%s' (or use --camera free)\n", camera.c_str());
    return 2;
  }
  if (!glfwInit()) {
    std::fprintf(stderr, "mearm-view: no display: GLFW cannot start (set DISPLAY, or run under xvfb-run; "
                         "for frames without a display use mearm render)\n");
    return 2;
  }
  const int width = 640, height = 480;
  GLFWwindow* window = glfwCreateWindow(width, height, "mearm-twin", nullptr, nullptr);
  if (!window) {
    glfwTerminate();
    std::fprintf(stderr, "mearm-view: no display: GLFW cannot open an OpenGL window (check the X server's GLX)\n");
    return 2;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);

  twin->SetArmPose(sim::HomePose(kinematics::PaperArm()));

  mjvCamera cam;
  mjvOption opt;
  mjvScene scn;
  mjrContext con;
  mjv_defaultCamera(&cam);
  mjv_defaultOption(&opt);
  mjv_defaultScene(&scn);
  mjr_defaultContext(&con);
  mjv_makeScene(twin->model(), &scn, 2000);
  mjr_makeContext(twin->model(), &con, mjFONTSCALE_100);
  // Every way out frees the scene, the context and the window.
  struct Release {
    mjvScene* scn;
    mjrContext* con;
    GLFWwindow* window;
    ~Release() {
      mjr_freeContext(con);
      mjv_freeScene(scn);
      glfwDestroyWindow(window);
      glfwTerminate();
    }
  } release{&scn, &con, window};
  if (cam_id >= 0) {
    cam.type = mjCAMERA_FIXED;
    cam.fixedcamid = cam_id;
  } else {
    cam.lookat[0] = 0.0, cam.lookat[1] = 0.3, cam.lookat[2] = 0.1;
    cam.distance = 1.0, cam.azimuth = 60, cam.elevation = -30;
  }
  std::vector<unsigned char> rgb(static_cast<std::size_t>(width) * height * 3);
  for (int frame = 0; !glfwWindowShouldClose(window) && (frames == 0 || frame < frames); ++frame) {
    const double t_end = twin->time_s() + 1.0 / 60.0;
    while (twin->time_s() < t_end) twin->Step();
    int w, h;
    glfwGetFramebufferSize(window, &w, &h);
    const mjrRect viewport = {0, 0, w, h};
    mjv_updateScene(twin->model(), twin->data(), &opt, nullptr, &cam, mjCAT_ALL, &scn);
    mjr_render(viewport, &scn, &con);
    if (frames > 0 && frame == frames - 1 && !screenshot.empty()) {
      rgb.resize(static_cast<std::size_t>(w) * h * 3);
      mjr_readPixels(rgb.data(), nullptr, viewport, &con);
      cv::Mat img(h, w, CV_8UC3, rgb.data()), out;
      cv::flip(img, out, 0);
      cv::cvtColor(out, out, cv::COLOR_RGB2BGR);
      std::vector<uchar> png;
      if (!media::EncodeImage(".png", out, &png)) {
        std::fprintf(stderr, "mearm-view: --screenshot %s: cannot encode the frame\n", screenshot.c_str());
        return 1;
      }
      try {
        io::WriteFileAtomically(screenshot, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
      } catch (const io::WriteError& e) {
        std::fprintf(stderr, "mearm-view: --screenshot %s\n", e.what());
        return 1;
      }
    }
    glfwSwapBuffers(window);
    glfwPollEvents();
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return Run(argc, argv); }
