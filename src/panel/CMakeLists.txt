# The panel's model of a running trial, fed by its event stream, the trial's
# child process, and the scripts that play it headless. No GL here: the
# window is app/panel_main.cc (mearm-panel).
mearm_add_library(panel SOURCES panel_model.cc trial_process.cc script.cc DEPS mearm::stream mearm::io)
