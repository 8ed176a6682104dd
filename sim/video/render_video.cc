#include "sim/video/render_video.h"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

namespace rehearse::sim {
namespace {

using SteadyClock = std::chrono::steady_clock;

double SecondsSince(SteadyClock::time_point start) {
  return std::chrono::duration<double>(SteadyClock::now() - start).count();
}

// Frames handed from the render thread to the encoder thread, in order, at most `capacity`
// waiting. Encoded images go back to a free list so a long video allocates `capacity` + 1
// images in all.
class FrameQueue {
 public:
  explicit FrameQueue(size_t capacity) : capacity_(capacity) {}

  // An image to render into: a recycled one when there is one.
  Image TakeFree() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (free_.empty()) return Image{};
    Image image = std::move(free_.back());
    free_.pop_back();
    return image;
  }

  // Queues a rendered frame; waits while the queue is full. False when the encoder has
  // stopped (the frame is dropped).
  bool Push(Image image) {
    std::unique_lock<std::mutex> lock(mutex_);
    not_full_.wait(lock, [&] { return ready_.size() < capacity_ || stopped_; });
    if (stopped_) return false;
    ready_.push_back(std::move(image));
    not_empty_.notify_one();
    return true;
  }

  // The next rendered frame; false once the producer closed the queue and it is empty, or
  // the queue was stopped.
  bool Pop(Image* image) {
    std::unique_lock<std::mutex> lock(mutex_);
    not_empty_.wait(lock, [&] { return !ready_.empty() || closed_ || stopped_; });
    if (stopped_ || ready_.empty()) return false;
    *image = std::move(ready_.front());
    ready_.pop_front();
    not_full_.notify_one();
    return true;
  }

  void Recycle(Image image) {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(image));
  }

  // No more frames will come; the consumer drains what is queued.
  void Close() {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
    not_empty_.notify_all();
  }

  // Either side gave up: both stop waiting, queued frames are dropped.
  void Stop() {
    std::lock_guard<std::mutex> lock(mutex_);
    stopped_ = true;
    not_empty_.notify_all();
    not_full_.notify_all();
  }

 private:
  const size_t capacity_;
  std::mutex mutex_;
  std::condition_variable not_full_;
  std::condition_variable not_empty_;
  std::deque<Image> ready_;
  std::vector<Image> free_;
  bool closed_ = false;
  bool stopped_ = false;
};

void CheckSizes(const Renderer& renderer, const VideoWriter& writer) {
  if (renderer.options().width != writer.options().width ||
      renderer.options().height != writer.options().height) {
    throw std::invalid_argument("RenderVideo: the renderer and the video differ in size");
  }
}

RenderVideoStats RenderSequentially(const FrameSource& source, int num_frames, const Camera& camera,
                                    Renderer* renderer, VideoWriter* writer,
                                    const FrameProgress& progress) {
  const auto start = SteadyClock::now();
  RenderVideoStats stats;
  Image image;
  const double fps = writer->options().fps;
  for (int k = 0; k < num_frames; ++k) {
    const auto render_start = SteadyClock::now();
    const FrameContent content = source(k, k / fps);
    renderer->Render(content.scene, camera, content.overlay, &image);
    stats.render_s += SecondsSince(render_start);
    const auto encode_start = SteadyClock::now();
    writer->WriteFrame(image);
    stats.encode_s += SecondsSince(encode_start);
    ++stats.frames;
    if (progress) progress(k + 1, num_frames);
  }
  const auto finish_start = SteadyClock::now();
  writer->Finish();
  stats.encode_s += SecondsSince(finish_start);
  stats.total_s = SecondsSince(start);
  return stats;
}

RenderVideoStats RenderPipelined(const FrameSource& source, int num_frames, const Camera& camera,
                                 Renderer* renderer, VideoWriter* writer,
                                 const FrameProgress& progress, size_t queue_frames) {
  const auto start = SteadyClock::now();
  RenderVideoStats stats;
  FrameQueue queue(queue_frames);
  std::exception_ptr encoder_error;
  // The encoder counts frames under this lock; the calling thread reads the count and calls
  // `progress` itself, so a callback that prints needs no lock of its own.
  std::mutex progress_mutex;
  int encoded = 0;
  double encode_s = 0.0;

  std::thread encoder([&] {
    try {
      Image image;
      while (queue.Pop(&image)) {
        const auto encode_start = SteadyClock::now();
        writer->WriteFrame(image);
        encode_s += SecondsSince(encode_start);
        queue.Recycle(std::move(image));
        std::lock_guard<std::mutex> lock(progress_mutex);
        ++encoded;
      }
    } catch (...) {
      encoder_error = std::current_exception();
      queue.Stop();
    }
  });

  int reported = 0;
  const auto report = [&] {
    if (!progress) return;
    int done = 0;
    {
      std::lock_guard<std::mutex> lock(progress_mutex);
      done = encoded;
    }
    if (done > reported) {
      reported = done;
      progress(done, num_frames);
    }
  };

  std::exception_ptr render_error;
  try {
    const double fps = writer->options().fps;
    for (int k = 0; k < num_frames; ++k) {
      const auto render_start = SteadyClock::now();
      const FrameContent content = source(k, k / fps);
      Image image = queue.TakeFree();
      renderer->Render(content.scene, camera, content.overlay, &image);
      stats.render_s += SecondsSince(render_start);
      if (!queue.Push(std::move(image))) break;  // the encoder failed; its error is rethrown
      ++stats.frames;
      report();
    }
    queue.Close();
  } catch (...) {
    render_error = std::current_exception();
    queue.Stop();
  }
  encoder.join();
  if (render_error) std::rethrow_exception(render_error);
  if (encoder_error) std::rethrow_exception(encoder_error);
  report();
  const auto finish_start = SteadyClock::now();
  writer->Finish();
  stats.encode_s = encode_s + SecondsSince(finish_start);
  stats.total_s = SecondsSince(start);
  return stats;
}

}  // namespace

RenderVideoStats RenderVideo(const FrameSource& source, int num_frames, const Camera& camera,
                             Renderer* renderer, VideoWriter* writer, const FrameProgress& progress,
                             const RenderVideoOptions& options) {
  CheckSizes(*renderer, *writer);
  if (options.queue_frames < 1) {
    throw std::invalid_argument("RenderVideo: queue_frames must be at least 1, got " +
                                std::to_string(options.queue_frames));
  }
  if (!options.pipelined) {
    return RenderSequentially(source, num_frames, camera, renderer, writer, progress);
  }
  return RenderPipelined(source, num_frames, camera, renderer, writer, progress,
                         static_cast<size_t>(options.queue_frames));
}

}  // namespace rehearse::sim
