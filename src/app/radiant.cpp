// `radiant`: the command line of app/main.cpp, in one process.
#include "app/render_job.h"

int main(int argc, char** argv) { return radiant::command_main(argc, argv, nullptr); }
