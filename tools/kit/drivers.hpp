// robogan-kit's two ways to run the kit (main.cpp picks one). Both throw cli::Failure.
#pragma once

#include "kit.hpp"

namespace robogan::kit {

// live_driver.cpp: on the SocketCAN bus setup.iface in real time, commands from the script or
// stdin, until quit, --duration-ms, SIGINT or SIGTERM.
void run_live(const Setup& setup);
// log_driver.cpp: sends nothing; the script on a virtual clock from 1700000000 s, the frames
// written to setup.log_path as a candump -L log (deterministic and instant).
void run_log(const Setup& setup);

// Both drivers end on SIGINT or SIGTERM: from this call on, stop_requested() turns true at one.
void catch_stop_signals();
bool stop_requested();

}  // namespace robogan::kit
