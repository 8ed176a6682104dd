#include "sim/video/video_writer.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/channel_layout.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libswresample/swresample.h>
#include <libswscale/swscale.h>
}

#include "sim/video/ffmpeg_util.h"

namespace rehearse::sim {
namespace {

// True when the AAC encoder lists `rate` among its sample rates.
bool SupportsRate(const AVCodec* codec, int rate) {
  if (codec->supported_samplerates == nullptr) return true;
  for (const int* r = codec->supported_samplerates; *r != 0; ++r) {
    if (*r == rate) return true;
  }
  return false;
}

}  // namespace

struct VideoWriter::Impl {
  std::string path;
  std::string temporary_path;
  VideoOptions options;
  AVFormatContext* format = nullptr;
  AVCodecContext* video = nullptr;
  AVCodecContext* audio = nullptr;
  AVStream* video_stream = nullptr;
  AVStream* audio_stream = nullptr;
  SwsContext* sws = nullptr;
  AVFrame* video_frame = nullptr;
  AVFrame* audio_frame = nullptr;
  AVPacket* packet = nullptr;
  AVRational frame_rate{30, 1};
  // The whole speech track, already at the encoder's rate and sample format (mono float).
  std::vector<float> audio_samples;
  int audio_rate = 0;
  size_t audio_position = 0;
  int frames = 0;
  bool file_open = false;
  bool finished = false;

  ~Impl() {
    av_packet_free(&packet);
    av_frame_free(&video_frame);
    av_frame_free(&audio_frame);
    sws_freeContext(sws);
    avcodec_free_context(&video);
    avcodec_free_context(&audio);
    if (format != nullptr) {
      if (file_open) avio_closep(&format->pb);
      avformat_free_context(format);
    }
    if (!finished && !temporary_path.empty()) {
      std::error_code ignored;
      std::filesystem::remove(temporary_path, ignored);
    }
  }

  [[noreturn]] void Fail(const std::string& what, int error) const {
    throw std::runtime_error(path + ": " + what + ": " + FfmpegError(error));
  }

  // Sends `frame` (nullptr flushes) and writes every packet the encoder returns.
  void Encode(AVCodecContext* context, AVStream* stream, AVFrame* frame) {
    int error = avcodec_send_frame(context, frame);
    if (error < 0) Fail("encoding failed", error);
    while (true) {
      error = avcodec_receive_packet(context, packet);
      if (error == AVERROR(EAGAIN) || error == AVERROR_EOF) return;
      if (error < 0) Fail("encoding failed", error);
      av_packet_rescale_ts(packet, context->time_base, stream->time_base);
      packet->stream_index = stream->index;
      error = av_interleaved_write_frame(format, packet);
      if (error < 0) Fail("cannot write", error);
    }
  }

  // Encodes whole audio frames up to sample `until` (all remaining samples, the last frame
  // short or zero-padded, when `final`).
  void EncodeAudio(size_t until, bool final) {
    if (audio == nullptr) return;
    const size_t frame_size = static_cast<size_t>(audio->frame_size);
    until = std::min(until, audio_samples.size());
    while (audio_position < until) {
      const size_t available = until - audio_position;
      if (available < frame_size && !final) return;
      const size_t count = std::min(available, frame_size);
      const bool small_last = (audio->codec->capabilities & AV_CODEC_CAP_SMALL_LAST_FRAME) != 0;
      const size_t frame_samples = (count < frame_size && !small_last) ? frame_size : count;
      if (const int error = av_frame_make_writable(audio_frame); error < 0) {
        Fail("audio frame", error);
      }
      audio_frame->nb_samples = static_cast<int>(frame_samples);
      auto* out = reinterpret_cast<float*>(audio_frame->data[0]);
      std::copy_n(audio_samples.begin() + static_cast<ptrdiff_t>(audio_position), count, out);
      std::fill(out + count, out + frame_samples, 0.0f);
      audio_frame->pts = static_cast<int64_t>(audio_position);
      Encode(audio, audio_stream, audio_frame);
      audio_position += count;
    }
  }

  void OpenVideo() {
    const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
    if (codec == nullptr) throw std::runtime_error(path + ": FFmpeg has no libx264 encoder");
    video_stream = avformat_new_stream(format, nullptr);
    video = avcodec_alloc_context3(codec);
    if (video_stream == nullptr || video == nullptr)
      throw std::runtime_error(path + ": out of memory");
    frame_rate = av_d2q(options.fps, 100000);
    video->width = options.width;
    video->height = options.height;
    video->pix_fmt = AV_PIX_FMT_YUV420P;
    video->time_base = av_inv_q(frame_rate);
    video->framerate = frame_rate;
    video->gop_size = std::max(1, static_cast<int>(std::lround(2 * options.fps)));
    if (format->oformat->flags & AVFMT_GLOBALHEADER) video->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    av_opt_set(video->priv_data, "preset", options.preset.c_str(), 0);
    av_opt_set(video->priv_data, "crf", std::to_string(options.crf).c_str(), 0);
    if (const int error = avcodec_open2(video, codec, nullptr); error < 0) {
      Fail("cannot open libx264", error);
    }
    avcodec_parameters_from_context(video_stream->codecpar, video);
    video_stream->time_base = video->time_base;
    video_stream->avg_frame_rate = frame_rate;

    video_frame = av_frame_alloc();
    video_frame->format = video->pix_fmt;
    video_frame->width = options.width;
    video_frame->height = options.height;
    if (av_frame_get_buffer(video_frame, 0) < 0) throw std::runtime_error(path + ": out of memory");
    sws =
        sws_getContext(options.width, options.height, AV_PIX_FMT_RGBA, options.width,
                       options.height, AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr, nullptr);
    if (sws == nullptr) throw std::runtime_error(path + ": cannot convert RGBA to yuv420p");
  }

  void OpenAudio(const AudioClip& clip) {
    const AVCodec* codec = avcodec_find_encoder(AV_CODEC_ID_AAC);
    if (codec == nullptr) throw std::runtime_error(path + ": FFmpeg has no AAC encoder");
    audio_rate = SupportsRate(codec, clip.sample_rate_hz) ? clip.sample_rate_hz : 48000;
    audio_stream = avformat_new_stream(format, nullptr);
    audio = avcodec_alloc_context3(codec);
    if (audio_stream == nullptr || audio == nullptr)
      throw std::runtime_error(path + ": out of memory");
    audio->sample_fmt = AV_SAMPLE_FMT_FLTP;
    audio->sample_rate = audio_rate;
    av_channel_layout_default(&audio->ch_layout, 1);
    audio->bit_rate = options.audio_bit_rate;
    audio->time_base = AVRational{1, audio_rate};
    if (format->oformat->flags & AVFMT_GLOBALHEADER) audio->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    if (const int error = avcodec_open2(audio, codec, nullptr); error < 0) {
      Fail("cannot open the AAC encoder", error);
    }
    avcodec_parameters_from_context(audio_stream->codecpar, audio);
    audio_stream->time_base = audio->time_base;

    audio_frame = av_frame_alloc();
    audio_frame->format = audio->sample_fmt;
    audio_frame->sample_rate = audio_rate;
    av_channel_layout_copy(&audio_frame->ch_layout, &audio->ch_layout);
    audio_frame->nb_samples = audio->frame_size;
    if (av_frame_get_buffer(audio_frame, 0) < 0) throw std::runtime_error(path + ": out of memory");

    // Convert (and if needed resample) the whole clip once, up front.
    SwrContext* swr = nullptr;
    AVChannelLayout mono;
    av_channel_layout_default(&mono, 1);
    int error = swr_alloc_set_opts2(&swr, &mono, AV_SAMPLE_FMT_FLT, audio_rate, &mono,
                                    AV_SAMPLE_FMT_S16, clip.sample_rate_hz, 0, nullptr);
    if (error < 0 || (error = swr_init(swr)) < 0) {
      swr_free(&swr);
      Fail("cannot set up the audio converter", error);
    }
    const int in_count = static_cast<int>(clip.samples.size());
    audio_samples.resize(static_cast<size_t>(swr_get_out_samples(swr, in_count)) + 64);
    auto* out = reinterpret_cast<uint8_t*>(audio_samples.data());
    const auto* in = reinterpret_cast<const uint8_t*>(clip.samples.data());
    const int capacity = static_cast<int>(audio_samples.size());
    int got = swr_convert(swr, &out, capacity, &in, in_count);
    if (got >= 0) {
      uint8_t* rest = out + static_cast<size_t>(got) * sizeof(float);
      const int tail = swr_convert(swr, &rest, capacity - got, nullptr, 0);
      got = tail >= 0 ? got + tail : tail;
    }
    swr_free(&swr);
    if (got < 0) Fail("cannot convert the audio", got);
    audio_samples.resize(static_cast<size_t>(got));
  }
};

VideoWriter::VideoWriter(const std::string& path, const VideoOptions& options)
    : impl_(std::make_unique<Impl>()) {
  if (options.width < 2 || options.height < 2 || options.width % 2 != 0 ||
      options.height % 2 != 0 || options.width > 8192 || options.height > 8192) {
    throw std::invalid_argument("video size " + std::to_string(options.width) + "x" +
                                std::to_string(options.height) +
                                ": expected even width and height from 2 to 8192");
  }
  if (!(options.fps > 0 && options.fps <= 240)) {
    throw std::invalid_argument("video frame rate " + std::to_string(options.fps) +
                                ": expected a number in (0, 240]");
  }
  const std::vector<std::string> presets = {"ultrafast", "superfast", "veryfast", "faster",
                                            "fast",      "medium",    "slow",     "slower",
                                            "veryslow",  "placebo"};
  if (std::find(presets.begin(), presets.end(), options.preset) == presets.end()) {
    throw std::invalid_argument("unknown libx264 preset '" + options.preset +
                                "' (expected ultrafast, superfast, veryfast, faster, fast, "
                                "medium, slow, slower, veryslow or placebo)");
  }
  if (options.crf < 0 || options.crf > 51) {
    throw std::invalid_argument("video crf " + std::to_string(options.crf) + ": expected 0 .. 51");
  }
  if (options.audio && options.audio->sample_rate_hz < 1000) {
    throw std::invalid_argument("audio sample rate " +
                                std::to_string(options.audio->sample_rate_hz) +
                                " Hz: expected at least 1000 Hz");
  }
  // libx264 prints its settings and statistics at info level for every file; keep the
  // terminal for warnings and errors unless someone asked for more.
  if (av_log_get_level() == AV_LOG_INFO) av_log_set_level(AV_LOG_WARNING);
  Impl& s = *impl_;
  s.path = path;
  s.options = options;
  // "NAME.tmp.PID.mp4" keeps the extension, which tells libavformat the container.
  const std::filesystem::path final_path(path);
  s.temporary_path = (final_path.parent_path() /
                      (final_path.stem().string() + ".tmp." + std::to_string(::getpid()) + ".mp4"))
                         .string();
  if (const int error =
          avformat_alloc_output_context2(&s.format, nullptr, "mp4", s.temporary_path.c_str());
      error < 0 || s.format == nullptr) {
    s.Fail("cannot create an MP4", error);
  }
  s.packet = av_packet_alloc();
  s.OpenVideo();
  if (options.audio) s.OpenAudio(*options.audio);
  if (const int error = avio_open(&s.format->pb, s.temporary_path.c_str(), AVIO_FLAG_WRITE);
      error < 0) {
    s.Fail("cannot open for writing", error);
  }
  s.file_open = true;
  if (const int error = avformat_write_header(s.format, nullptr); error < 0) {
    s.Fail("cannot write the MP4 header", error);
  }
}

VideoWriter::~VideoWriter() = default;

void VideoWriter::WriteFrame(const Image& frame) {
  Impl& s = *impl_;
  if (s.finished) throw std::runtime_error(s.path + ": frame written after Finish()");
  if (frame.width != s.options.width || frame.height != s.options.height ||
      frame.rgba.size() !=
          static_cast<size_t>(frame.width) * static_cast<size_t>(frame.height) * 4) {
    throw std::invalid_argument(s.path + ": frame of " + std::to_string(frame.width) + "x" +
                                std::to_string(frame.height) + ", the video is " +
                                std::to_string(s.options.width) + "x" +
                                std::to_string(s.options.height));
  }
  if (const int error = av_frame_make_writable(s.video_frame); error < 0) {
    s.Fail("video frame", error);
  }
  const uint8_t* source[4] = {frame.rgba.data(), nullptr, nullptr, nullptr};
  const int source_stride[4] = {frame.width * 4, 0, 0, 0};
  sws_scale(s.sws, source, source_stride, 0, frame.height, s.video_frame->data,
            s.video_frame->linesize);
  s.video_frame->pts = s.frames;
  s.Encode(s.video, s.video_stream, s.video_frame);
  ++s.frames;
  // Audio up to the end of this frame, so the muxer interleaves the two closely.
  const double end_s = s.frames * av_q2d(av_inv_q(s.frame_rate));
  s.EncodeAudio(static_cast<size_t>(std::llround(end_s * s.audio_rate)), /*final=*/false);
}

void VideoWriter::Finish() {
  Impl& s = *impl_;
  if (s.finished) return;
  s.EncodeAudio(s.audio_samples.size(), /*final=*/true);
  if (s.audio != nullptr) s.Encode(s.audio, s.audio_stream, nullptr);
  s.Encode(s.video, s.video_stream, nullptr);
  if (const int error = av_write_trailer(s.format); error < 0) {
    s.Fail("cannot write the MP4 index", error);
  }
  avio_closep(&s.format->pb);
  s.file_open = false;
  std::error_code error;
  std::filesystem::rename(s.temporary_path, s.path, error);
  if (error) {
    throw std::runtime_error(s.path +
                             ": cannot move the finished video into place: " + error.message());
  }
  s.finished = true;
}

int VideoWriter::frames_written() const { return impl_->frames; }

const std::string& VideoWriter::path() const { return impl_->path; }

const VideoOptions& VideoWriter::options() const { return impl_->options; }

}  // namespace rehearse::sim
