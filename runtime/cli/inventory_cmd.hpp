// robogan inventory: the module inventory heard on a CAN bus (live, SocketCAN) or in a candump -L
// log, as a table, JSON, or the limits of a design request. Also the entry point for
// `robogan design --iface IFACE`: read_live_inventory() returns the live limits and the modules
// excluded, with reasons.
#pragma once

#include <string>
#include <vector>

#include "robogan/can/limits.hpp"
#include "robogan/can/tracker.hpp"
#include "robogan/design.hpp"
#include "robogan/module_limits.hpp"

namespace robogan::cli {

struct InventoryModule {
  int node = 0;
  Module type = Module::kNone;
  std::string state;     // NMT state: operational, stopped, pre-operational, boot-up, unknown
  bool available = false;
  std::string reason;    // why it is excluded ("timed out: silent 412 ms > 3 x 100 ms"); empty when available
  long long age_ms = 0;  // since its last heartbeat
};

struct LiveInventory {
  std::string source;                    // the interface or the log file
  can::TypeCounts available{};           // available modules per type (0 for a type never heard)
  // The design limits they make: at most six of a type, as a design has six ports.
  ModuleLimits limits() const { return can::to_module_limits(available); }
  std::vector<InventoryModule> modules;  // every module heard, by node id
  std::vector<InventoryModule> excluded() const;
};

struct InventoryOptions {
  int listen_ms = 1000;         // how long to listen before answering
  can::TrackerConfig tracker;   // --timeout-periods sets tracker.timeout_periods
};

// Listens on iface; false with a one-line message ("can9: no such CAN interface") on failure.
bool read_live_inventory(const std::string& iface, const InventoryOptions& options, LiveInventory* out,
                         std::string* error);
// The inventory at the end of a candump -L log; false with "FILE:LINE: problem" on failure.
bool read_inventory_log(const std::string& path, const InventoryOptions& options, LiveInventory* out,
                        std::string* error);

}  // namespace robogan::cli
