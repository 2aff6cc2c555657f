# The trial as a library: one sorting trial on any backend (sim, hil,
# serial), its observers and controls, its files, and campaigns of them.
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
mearm_add_library(trial
  SOURCES
    trial_config.cc
    model_files.cc
    cell.cc
    run_trial.cc
    twin_trial.cc
    serial_trial.cc
    physics_judge.cc
    frame_judge.cc
    controller_events.cc
    wiring.cc
    link_events.cc
    pacer.cc
    outputs.cc
    video.cc
    summary.cc
    intervals.cc
    report.cc
    campaign.cc
    campaign_files.cc
    merge.cc
    sweep.cc
    targets.cc
    calibrate.cc
    pickmap.cc
    workers.cc
    event_stream.cc
  DEPS mearm::io mearm::config mearm::control mearm::sim mearm::sim_render mearm::vision mearm::capture mearm::serial
       mearm::stats mearm::stream nlohmann_json::nlohmann_json mearm::media)

# `backend: hil` when the firmware and simavr are there.
if(TARGET mearm_hil AND TARGET firmware)
  target_link_libraries(mearm_trial PUBLIC mearm::hil)
  target_compile_definitions(mearm_trial PRIVATE MEARM_HAVE_HIL)
  add_dependencies(mearm_trial firmware)
endif()
