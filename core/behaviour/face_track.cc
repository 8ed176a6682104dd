#include "core/behaviour/face_track.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "core/behaviour/ramp.h"

namespace rehearse::core {

FaceTimelineTrack::FaceTimelineTrack(const RobotModel& head, Eigen::VectorXd neutral)
    : head_(&head), neutral_(std::move(neutral)) {
  if (neutral_.size() != head.num_positions()) {
    throw std::invalid_argument("FaceTimelineTrack: " + std::to_string(neutral_.size()) +
                                " neutral values for " + head.name() + "'s " +
                                std::to_string(head.num_positions()) + " coordinates");
  }
}

void FaceTimelineTrack::AddCue(double start_s, const std::vector<double>& times_s,
                               const Eigen::MatrixXd& q) {
  if (times_s.empty() || static_cast<Eigen::Index>(times_s.size()) != q.rows() ||
      q.cols() != head_->num_positions()) {
    throw std::invalid_argument(
        "FaceTimelineTrack::AddCue: expected one row of " + std::to_string(head_->num_positions()) +
        " coordinates per time, found " + std::to_string(q.rows()) + "×" +
        std::to_string(q.cols()) + " for " + std::to_string(times_s.size()) + " times");
  }
  PlacedFaceCue cue;
  cue.start_s = start_s;
  cue.times_s = times_s;
  for (double& t : cue.times_s) t -= times_s.front();
  cue.q = q;
  // The ramps are sized for the move from what the head shows just outside the cue.
  const Eigen::VectorXd first = q.row(0).transpose();
  const Eigen::VectorXd last = q.row(q.rows() - 1).transpose();
  cue.ramp_in_s = RampDuration(*head_, At(start_s - 1e-9), first);
  cue.ramp_out_s = RampDuration(*head_, last, At(cue.end_s() + 1e-9));
  cues_.push_back(std::move(cue));
}

Eigen::VectorXd FaceTimelineTrack::At(double t_s) const {
  Eigen::VectorXd q = neutral_;
  for (const PlacedFaceCue& cue : cues_) {
    const double end_s = cue.end_s();
    if (t_s >= cue.start_s && t_s <= end_s) {
      q = InterpolatePose(cue.times_s, cue.q, t_s - cue.start_s);
    } else if (t_s < cue.start_s && t_s >= cue.start_s - cue.ramp_in_s) {
      const double s = MinimumJerk((t_s - (cue.start_s - cue.ramp_in_s)) / cue.ramp_in_s);
      q += s * (cue.q.row(0).transpose() - q);
    } else if (t_s > end_s && t_s <= end_s + cue.ramp_out_s) {
      const double s = MinimumJerk((t_s - end_s) / cue.ramp_out_s);
      const Eigen::VectorXd last = cue.q.row(cue.q.rows() - 1).transpose();
      q = last + s * (q - last);
    }
  }
  return q;
}

JointTrajectory FaceTimelineTrack::Sample(double duration_s, double hz) const {
  if (!(hz > 0.0) || !(duration_s >= 0.0)) {
    throw std::invalid_argument("FaceTimelineTrack::Sample: expected hz > 0 and duration ≥ 0");
  }
  JointTrajectory out;
  out.joint_names = head_->position_names();
  out.source = "face track";
  const int frames = static_cast<int>(std::floor(duration_s * hz + 1e-9)) + 1;
  out.positions.resize(frames, static_cast<Eigen::Index>(out.joint_names.size()));
  for (int f = 0; f < frames; ++f) {
    out.times_s.push_back(f / hz);
    out.positions.row(f) = At(out.times_s.back()).transpose();
  }
  return out;
}

}  // namespace rehearse::core
