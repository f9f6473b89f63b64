// sdk::Motion: joint coordinates per frame at a frame rate.
#pragma once

#include <string>
#include <vector>

namespace choreo::sdk {

/// A sampled motion: `frames` holds frame_count × coordinate_count reals, row-major.
struct Motion {
  double fps = 30.0;                          ///< frames per second
  std::vector<std::string> coordinate_names;  ///< one name per coordinate
  std::vector<double> frames;                 ///< row-major samples
  /// Number of coordinates per frame.
  size_t coordinate_count() const { return coordinate_names.size(); }
  /// Number of frames.
  size_t frame_count() const {
    return coordinate_names.empty() ? 0 : frames.size() / coordinate_names.size();
  }
};

}  // namespace choreo::sdk
