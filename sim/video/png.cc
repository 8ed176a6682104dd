#include "sim/video/png.h"

#include <cstring>
#include <memory>
#include <stdexcept>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/frame.h>
#include <libswscale/swscale.h>
}

#include "core/common/atomic_file.h"
#include "sim/video/ffmpeg_util.h"

namespace rehearse::sim {
namespace {

struct CodecContextDeleter {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FrameDeleter {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketDeleter {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct FormatDeleter {
  void operator()(AVFormatContext* f) const { avformat_close_input(&f); }
};

}  // namespace

std::vector<uint8_t> EncodePng(const Image& image) {
  if (image.width < 1 || image.height < 1) {
    throw std::invalid_argument("EncodePng: empty image");
  }
  const AVCodec* codec = avcodec_find_encoder(AV_CODEC_ID_PNG);
  if (codec == nullptr) throw std::runtime_error("EncodePng: FFmpeg has no PNG encoder");
  std::unique_ptr<AVCodecContext, CodecContextDeleter> context(avcodec_alloc_context3(codec));
  context->width = image.width;
  context->height = image.height;
  context->pix_fmt = AV_PIX_FMT_RGBA;
  context->time_base = AVRational{1, 1};
  if (const int error = avcodec_open2(context.get(), codec, nullptr); error < 0) {
    throw std::runtime_error("EncodePng: cannot open the PNG encoder: " + FfmpegError(error));
  }
  std::unique_ptr<AVFrame, FrameDeleter> frame(av_frame_alloc());
  frame->format = AV_PIX_FMT_RGBA;
  frame->width = image.width;
  frame->height = image.height;
  if (av_frame_get_buffer(frame.get(), 0) < 0) throw std::runtime_error("EncodePng: out of memory");
  const size_t row_bytes = static_cast<size_t>(image.width) * 4;
  for (int y = 0; y < image.height; ++y) {
    std::memcpy(frame->data[0] + static_cast<ptrdiff_t>(y) * frame->linesize[0],
                image.rgba.data() + static_cast<size_t>(y) * row_bytes, row_bytes);
  }
  frame->pts = 0;
  std::unique_ptr<AVPacket, PacketDeleter> packet(av_packet_alloc());
  std::vector<uint8_t> bytes;
  int error = avcodec_send_frame(context.get(), frame.get());
  if (error >= 0) error = avcodec_send_frame(context.get(), nullptr);
  while (error >= 0) {
    error = avcodec_receive_packet(context.get(), packet.get());
    if (error < 0) break;
    bytes.insert(bytes.end(), packet->data, packet->data + packet->size);
    av_packet_unref(packet.get());
  }
  if (error != AVERROR_EOF || bytes.empty()) {
    throw std::runtime_error("EncodePng: encoding failed: " + FfmpegError(error));
  }
  return bytes;
}

void WritePng(const Image& image, const std::string& path) {
  const std::vector<uint8_t> bytes = EncodePng(image);
  core::WriteFileAtomically(path, std::string(bytes.begin(), bytes.end()));
}

Image ReadPng(const std::string& path) {
  AVFormatContext* raw = nullptr;
  if (const int error = avformat_open_input(&raw, path.c_str(), nullptr, nullptr); error < 0) {
    throw std::runtime_error(path + ": cannot open: " + FfmpegError(error));
  }
  std::unique_ptr<AVFormatContext, FormatDeleter> format(raw);
  if (avformat_find_stream_info(format.get(), nullptr) < 0 || format->nb_streams < 1 ||
      format->streams[0]->codecpar->codec_type != AVMEDIA_TYPE_VIDEO) {
    throw std::runtime_error(path + ": not a picture");
  }
  const AVCodecParameters* parameters = format->streams[0]->codecpar;
  const AVCodec* codec = avcodec_find_decoder(parameters->codec_id);
  if (codec == nullptr) throw std::runtime_error(path + ": no decoder for this picture format");
  std::unique_ptr<AVCodecContext, CodecContextDeleter> context(avcodec_alloc_context3(codec));
  avcodec_parameters_to_context(context.get(), parameters);
  if (const int error = avcodec_open2(context.get(), codec, nullptr); error < 0) {
    throw std::runtime_error(path + ": cannot open the decoder: " + FfmpegError(error));
  }
  std::unique_ptr<AVPacket, PacketDeleter> packet(av_packet_alloc());
  std::unique_ptr<AVFrame, FrameDeleter> frame(av_frame_alloc());
  bool decoded = false;
  while (!decoded && av_read_frame(format.get(), packet.get()) >= 0) {
    if (avcodec_send_packet(context.get(), packet.get()) >= 0 &&
        avcodec_receive_frame(context.get(), frame.get()) >= 0) {
      decoded = true;
    }
    av_packet_unref(packet.get());
  }
  if (!decoded) {
    avcodec_send_packet(context.get(), nullptr);
    decoded = avcodec_receive_frame(context.get(), frame.get()) >= 0;
  }
  if (!decoded) throw std::runtime_error(path + ": no picture could be decoded");
  Image image = Image::Filled(frame->width, frame->height, {0, 0, 0, 0});
  SwsContext* sws = sws_getContext(
      frame->width, frame->height, static_cast<AVPixelFormat>(frame->format), frame->width,
      frame->height, AV_PIX_FMT_RGBA, SWS_POINT, nullptr, nullptr, nullptr);
  if (sws == nullptr) throw std::runtime_error(path + ": unsupported pixel format");
  uint8_t* destination[4] = {image.rgba.data(), nullptr, nullptr, nullptr};
  const int destination_stride[4] = {image.width * 4, 0, 0, 0};
  sws_scale(sws, frame->data, frame->linesize, 0, frame->height, destination, destination_stride);
  sws_freeContext(sws);
  return image;
}

}  // namespace rehearse::sim
