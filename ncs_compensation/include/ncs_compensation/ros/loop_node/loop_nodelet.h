/**
 * @file loop_nodelet.h
 * @brief A loop node (LoopNodeBase) as a nodelet: the same class as in the node process, built in
 *        onInit from the nodelet's NodeHandles and started without a spinner of its own (the
 *        manager spins the nodelet's queue); the destructor (unload, manager shutdown) stops and
 *        joins its threads and publishes the final counters. onInit never blocks.
 *
 * Real time: the node's own threads (loop queue, actuator tick, proxy release, plant step) lift
 * themselves with promoteToRealtime(), which changes only the calling thread. A nodelet never
 * changes the manager's process-wide policy (runNode does that for a node process): run the
 * nodelets in `loop_manager` (src/nodes/loop_manager_main.cpp), which sets it like runNode, for
 * the same priorities as the node processes (docs/ros_loop.md "Nodelets").
 */
#pragma once

#include <nodelet/nodelet.h>

#include <memory>

#include "ncs_compensation/common/config_error.h"

namespace ncs {

template <class Node>
class LoopNodelet : public nodelet::Nodelet {
 public:
  ~LoopNodelet() override { node_.reset(); }  // Node's destructor stops and joins its threads

 private:
  void onInit() override {
    try {
      node_ = std::make_unique<Node>(getNodeHandle(), getPrivateNodeHandle());
    } catch (const ConfigError& e) {
      NODELET_FATAL("%s: invalid configuration: %s", getName().c_str(), e.what());
      throw;
    }
    node_->start(false);
  }

  std::unique_ptr<Node> node_;
};

}  // namespace ncs
