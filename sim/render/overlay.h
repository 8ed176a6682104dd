#pragma once

#include <optional>
#include <string>

#include "sim/render/image.h"

namespace rehearse::sim {

/// Text drawn over a rendered frame.
struct FrameOverlay {
  /// Scenario time shown in the top-left corner as "t 1.23 s"; nothing when unset.
  std::optional<double> time_s;
  /// Speech text shown as a subtitle at the bottom, centred and wrapped; nothing when empty.
  std::string subtitle;
  /// A short safety message shown in red in the top-right corner (e.g. "joint limit:
  /// left_elbow_joint"); nothing when empty.
  std::string verdict;
};

/// Font scale that keeps overlay text readable at this image height (1 up to 359 rows, 2 up
/// to 599, and so on).
int OverlayScale(int image_height);

/// Draws the overlay onto the image in place (time, subtitle on a dark band, verdict).
void DrawOverlay(const FrameOverlay& overlay, Image* image);

}  // namespace rehearse::sim
