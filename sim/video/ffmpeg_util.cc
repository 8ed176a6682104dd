#include "sim/video/ffmpeg_util.h"

extern "C" {
#include <libavutil/error.h>
}

namespace rehearse::sim {

std::string FfmpegError(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof(text));
  return text;
}

}  // namespace rehearse::sim
