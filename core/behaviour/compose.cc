#include "core/behaviour/compose.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rehearse::core {
namespace {

std::string Where(const ClipPlacement& p, size_t index) {
  return p.location.empty() ? "clips[" + std::to_string(index) + "]" : p.location;
}

const Clip& Lookup(const ClipPlacement& p, size_t index, const ClipLibrary& library) {
  try {
    return library.Get(p.clip);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(Where(p, index) + ": " + e.what());
  }
}

struct Placed {
  double start_s;
  double end_s;
  ClipCurve curve;
};

}  // namespace

double ComposedDuration(const std::vector<ClipPlacement>& placements, const ClipLibrary& library) {
  double end_s = 0.0;
  for (size_t i = 0; i < placements.size(); ++i) {
    end_s = std::max(end_s, placements[i].start_s + Lookup(placements[i], i, library).duration_s);
  }
  return end_s;
}

void CheckClipPlacements(const std::vector<ClipPlacement>& placements, const ClipLibrary& library) {
  std::vector<size_t> order(placements.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return placements[a].start_s < placements[b].start_s;
  });
  std::vector<double> ends_s;
  for (size_t i : order) {
    const ClipPlacement& p = placements[i];
    if (!(p.start_s >= 0.0) || !std::isfinite(p.start_s)) {
      throw std::runtime_error(Where(p, i) + ": start_s must be a time ≥ 0 s, found " +
                               std::to_string(p.start_s));
    }
    const Clip& clip = Lookup(p, i, library);
    const auto still_playing = std::count_if(ends_s.begin(), ends_s.end(),
                                             [&](double end_s) { return end_s > p.start_s; });
    if (still_playing >= 2) {
      throw std::runtime_error(Where(p, i) + ": clip '" + p.clip + "' at " +
                               std::to_string(p.start_s) +
                               " s would play while two other clips still play (at most two "
                               "clips may overlap, and they cross-fade)");
    }
    ends_s.push_back(p.start_s + clip.duration_s);
  }
}

JointTrajectory ComposeClips(const std::vector<ClipPlacement>& placements,
                             const ClipLibrary& library, const RobotModel& model, double fps,
                             double min_duration_s) {
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    throw std::invalid_argument("ComposeClips: fps must be positive, got " + std::to_string(fps));
  }
  CheckClipPlacements(placements, library);
  std::vector<Placed> placed;
  for (const ClipPlacement& p : placements) {
    const Clip& clip = library.Get(p.clip);
    placed.push_back({p.start_s, p.start_s + clip.duration_s, ClipCurve(clip, model)});
  }
  std::stable_sort(placed.begin(), placed.end(),
                   [](const Placed& a, const Placed& b) { return a.start_s < b.start_s; });

  double end_s = min_duration_s;
  for (const Placed& p : placed) end_s = std::max(end_s, p.end_s);
  const int last = static_cast<int>(std::ceil(end_s * fps - 1e-9));
  const Eigen::VectorXd standing = model.default_positions();

  JointTrajectory out;
  out.joint_names = model.position_names();
  out.source = "composed clips";
  out.positions.resize(last + 1, model.num_positions());
  for (int f = 0; f <= last; ++f) {
    const double t = f / fps;
    out.times_s.push_back(t);
    // The clips playing at t, in start order (at most two, checked above).
    const Placed* first = nullptr;
    const Placed* second = nullptr;
    for (const Placed& p : placed) {
      if (t <= p.start_s || t >= p.end_s) continue;
      (first == nullptr ? first : second) = &p;
    }
    Eigen::VectorXd q = standing;
    if (first != nullptr && second == nullptr) {
      q = first->curve.Pose(t - first->start_s);
    } else if (second != nullptr) {
      const double overlap_s = first->end_s - second->start_s;
      const double tau = std::clamp((t - second->start_s) / overlap_s, 0.0, 1.0);
      const double w = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
      q = (1.0 - w) * first->curve.Pose(t - first->start_s) +
          w * second->curve.Pose(t - second->start_s);
    }
    out.positions.row(f) = q.transpose();
  }
  return out;
}

}  // namespace rehearse::core
