#pragma once

#include <string>

namespace rehearse::sim {

/// FFmpeg's text for an error code (AVERROR), e.g. "Invalid data found when processing input".
std::string FfmpegError(int code);

}  // namespace rehearse::sim
