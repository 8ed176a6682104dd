#include "sim/video/media_probe.h"

#include <memory>
#include <stdexcept>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

#include "sim/video/ffmpeg_util.h"

namespace rehearse::sim {
namespace {

struct Input {
  AVFormatContext* format = nullptr;
  ~Input() { avformat_close_input(&format); }
};

void Open(const std::string& path, Input* input) {
  if (const int error = avformat_open_input(&input->format, path.c_str(), nullptr, nullptr);
      error < 0) {
    throw std::runtime_error(path + ": cannot open: " + FfmpegError(error));
  }
  if (const int error = avformat_find_stream_info(input->format, nullptr); error < 0) {
    throw std::runtime_error(path + ": cannot read the streams: " + FfmpegError(error));
  }
}

}  // namespace

MediaInfo ProbeMedia(const std::string& path) {
  Input input;
  Open(path, &input);
  AVFormatContext* format = input.format;
  MediaInfo info;
  info.container = format->iformat->name;
  const int video = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  const int audio = av_find_best_stream(format, AVMEDIA_TYPE_AUDIO, -1, -1, nullptr, 0);
  if (video >= 0) {
    const AVStream* stream = format->streams[video];
    info.video_codec = avcodec_get_name(stream->codecpar->codec_id);
    info.width = stream->codecpar->width;
    info.height = stream->codecpar->height;
    info.fps = av_q2d(stream->avg_frame_rate);
  }
  int64_t audio_ticks = 0;
  if (audio >= 0) {
    const AVStream* stream = format->streams[audio];
    info.has_audio = true;
    info.audio_codec = avcodec_get_name(stream->codecpar->codec_id);
    info.audio_sample_rate_hz = stream->codecpar->sample_rate;
    info.audio_channels = stream->codecpar->ch_layout.nb_channels;
  }
  AVPacket* packet = av_packet_alloc();
  while (av_read_frame(format, packet) >= 0) {
    if (packet->stream_index == video && packet->stream_index >= 0) ++info.video_frames;
    if (packet->stream_index == audio && audio >= 0) audio_ticks += packet->duration;
    av_packet_unref(packet);
  }
  av_packet_free(&packet);
  if (audio >= 0) {
    const AVStream* stream = format->streams[audio];
    const double ticks_s = static_cast<double>(audio_ticks) * av_q2d(stream->time_base);
    const double priming_s =
        info.audio_sample_rate_hz > 0
            ? static_cast<double>(stream->codecpar->initial_padding) / info.audio_sample_rate_hz
            : 0.0;
    info.audio_duration_s = ticks_s - priming_s;
  }
  return info;
}

std::vector<Image> DecodeVideoFrames(const std::string& path, int max_frames) {
  Input input;
  Open(path, &input);
  AVFormatContext* format = input.format;
  const int video = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (video < 0) throw std::runtime_error(path + ": no video stream");
  const AVCodecParameters* parameters = format->streams[video]->codecpar;
  const AVCodec* codec = avcodec_find_decoder(parameters->codec_id);
  if (codec == nullptr) throw std::runtime_error(path + ": no decoder for its video codec");
  AVCodecContext* context = avcodec_alloc_context3(codec);
  std::unique_ptr<AVCodecContext, void (*)(AVCodecContext*)> context_owner(
      context, [](AVCodecContext* c) { avcodec_free_context(&c); });
  avcodec_parameters_to_context(context, parameters);
  if (const int error = avcodec_open2(context, codec, nullptr); error < 0) {
    throw std::runtime_error(path + ": cannot open the video decoder: " + FfmpegError(error));
  }
  std::vector<Image> frames;
  AVPacket* packet = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  SwsContext* sws = nullptr;
  const auto drain = [&] {
    while (static_cast<int>(frames.size()) < max_frames &&
           avcodec_receive_frame(context, frame) >= 0) {
      Image image = Image::Filled(frame->width, frame->height, {0, 0, 0, 255});
      sws = sws_getCachedContext(
          sws, frame->width, frame->height, static_cast<AVPixelFormat>(frame->format), frame->width,
          frame->height, AV_PIX_FMT_RGBA, SWS_BILINEAR, nullptr, nullptr, nullptr);
      uint8_t* destination[4] = {image.rgba.data(), nullptr, nullptr, nullptr};
      const int stride[4] = {image.width * 4, 0, 0, 0};
      sws_scale(sws, frame->data, frame->linesize, 0, frame->height, destination, stride);
      frames.push_back(std::move(image));
      av_frame_unref(frame);
    }
  };
  while (static_cast<int>(frames.size()) < max_frames && av_read_frame(format, packet) >= 0) {
    if (packet->stream_index == video) avcodec_send_packet(context, packet);
    av_packet_unref(packet);
    drain();
  }
  avcodec_send_packet(context, nullptr);
  drain();
  sws_freeContext(sws);
  av_frame_free(&frame);
  av_packet_free(&packet);
  return frames;
}

}  // namespace rehearse::sim
