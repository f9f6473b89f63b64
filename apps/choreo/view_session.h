// The host side of `choreo view`: a ViewerSession over a prepared world, keeping every shown
// frame's snapshot so the timeline can scrub back and restore a state exactly.
#pragma once

#include <string>
#include <vector>

#include "choreo/core/world.h"
#include "choreo/sdk/viewer.h"

namespace choreo::app {

class ViewSession final : public sdk::ViewerSession {
 public:
  /// `world` must be prepared and outlive the session. `max_frames` caps the history.
  explicit ViewSession(core::World& world, int max_frames = 20000);

  double Time() const override;
  double TimeStep() const override;
  sdk::Status Step(int steps) override;
  int FrameCount() const override { return static_cast<int>(history_.size()); }
  int CurrentFrame() const override { return current_; }
  sdk::Status SeekFrame(int frame) override;
  void BuildDrawList(sdk::DrawList& out) override;
  sdk::Camera SceneCamera() override;
  std::vector<sdk::ViewedObject> Objects() override;
  sdk::Result<sdk::Value> GetParam(const std::string& object, const std::string& name) override;
  sdk::Status SetParam(const std::string& object, const std::string& name, const sdk::Value& value) override;
  sdk::Result<std::vector<double>> ReadProbe(const std::string& object, const std::string& probe) override;
  bool Pick(const sdk::PickEvent& event) override;
  std::string StatusLine() const override { return status_; }

 private:
  core::World& world_;
  int max_frames_;
  std::vector<std::string> history_;  // snapshot per frame
  int current_ = 0;
  std::string status_;
  int drag_owner_ = -1;  // world index of the object that took the last press, until its release
};

}  // namespace choreo::app
