#include "app/cli_common.h"

int main(int argc, char** argv) { return mearm::app::RunCli(argc, argv); }
