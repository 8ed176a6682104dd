#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/face/blendshapes.h"

namespace rehearse::core {

/// A face performance: per frame the 52 ARKit coefficients and the head angles, as a face input
/// vector x (kNumFaceInputs values: blendshapes in Apple's order, 0..1, then head yaw, pitch and
/// roll in rad), plus the eye rotations when the file gives them.
struct BlendshapeTrack {
  /// Frame times (s), strictly increasing, starting where the file starts (Live Link Face
  /// timecodes are made relative to the first frame).
  std::vector<double> times_s;
  /// values(frame, i): face input i (see FaceInputName).
  Eigen::MatrixXd values;
  /// Live Link Face eye rotations per frame, rad: left yaw, pitch, roll, right yaw, pitch,
  /// roll. Zero columns when the file has none.
  Eigen::MatrixXd eye_angles_rad;
  /// Face inputs the file did not give (held at 0), by name.
  std::vector<std::string> missing;
  /// Where the track came from, for messages.
  std::string source;
  /// The rate its Live Link Face timecodes were read at (given or detected); 0 for other
  /// formats.
  double timecode_fps = 0.0;

  int num_frames() const { return static_cast<int>(times_s.size()); }
};

/// BlendshapeReadOptions::timecode_fps value that detects the rate from the file.
inline constexpr double kDetectTimecodeFps = 0.0;

/// How blendshape files are read.
struct BlendshapeReadOptions {
  /// Positional order of JSON weight rows that carry no names (the file's own "order" key wins).
  BlendshapeOrder order = BlendshapeOrder::kApple;
  /// Frame rate of Live Link Face timecodes `HH:MM:SS:FF.mmm` (the FF field counts frames).
  /// The file does not say its rate; kDetectTimecodeFps takes the smallest of the usual rates
  /// (24, 25, 30, 48, 50, 60) above every frame field of the file.
  double timecode_fps = 60.0;
  /// Coefficients within this much outside [0, 1] are clamped into it; further out refused.
  double tolerance = 0.02;
};

/// Reads a Live Link Face CSV: header `Timecode, BlendShapeCount (or BlendshapeCount),
/// EyeBlinkLeft, ...` with the 52 PascalCase ARKit names, optional HeadYaw, HeadPitch, HeadRoll
/// and LeftEyeYaw … RightEyeRoll columns (rad). Headers match case-insensitively and by name,
/// in any order; all 52 blendshapes are required. Throws std::runtime_error
/// "FILE:LINE:COLUMN: ..." on: unknown or duplicate columns, missing blendshapes, ragged rows,
/// a bad timecode (fields out of range, frames ≥ fps), non-increasing time, non-numeric cells,
/// NaN/Inf, a coefficient outside [0, 1] beyond the tolerance, a head or eye angle beyond ±π.
BlendshapeTrack ReadLiveLinkFaceCsv(const std::string& path,
                                    const BlendshapeReadOptions& options = {});

/// Reads a plain CSV: `time` (s) then any of the 52 ARKit names and headYaw, headPitch,
/// headRoll (rad), by name, case-insensitive, in any order (MediaPipe's `_neutral` column is
/// accepted and ignored); names left out hold 0 and are listed in `missing`. Same checks as the
/// Live Link Face reader; times must be finite and strictly increasing.
BlendshapeTrack ReadBlendshapeCsv(const std::string& path,
                                  const BlendshapeReadOptions& options = {});

/// Reads JSON: {"times": [...] or "fps": F, "names": [...] (by name) or "order":
/// "apple|emotalk|mediapipe" (positional; without either, options.order), "weights":
/// [[...], ...], "head": [[yaw, pitch, roll], ...] (optional, rad)}. Any other key is refused.
/// Messages name the file and the key, e.g. `weights[3][7]`.
BlendshapeTrack ReadBlendshapeJson(const std::string& path,
                                   const BlendshapeReadOptions& options = {});

/// Picks the reader: .json → JSON; .csv whose first header cell is `Timecode` → Live Link Face;
/// other .csv → plain. Throws on any other extension.
BlendshapeTrack ReadBlendshapes(const std::string& path, const BlendshapeReadOptions& options = {});

/// The track resampled at `hz` from its first frame (frames k / hz while within its span, the
/// last frame at or before its end), values and eye angles interpolated linearly. Mapping a
/// track at the rate it will be played keeps the solver's speed and acceleration bounds true
/// at that rate. Throws std::invalid_argument for hz ≤ 0 or an empty track.
BlendshapeTrack ResampleBlendshapeTrack(const BlendshapeTrack& track, double hz);

/// Writes a Live Link Face CSV (timecodes at `fps`, BlendShapeCount 61, the 52 PascalCase
/// names, head and eye angles), so a MetaHuman/ARKit rig can preview the performance. Times
/// are written as timecodes from 00:00:00:00.000, with the fraction of a frame after the dot.
/// Atomic (temporary file + rename); throws std::runtime_error naming the path.
void WriteLiveLinkFaceCsv(const BlendshapeTrack& track, const std::string& path, double fps = 60.0);

/// Writes a plain CSV: `time`, the names of `order` (MediaPipe's `_neutral` as 0), then the head
/// angles; numbers in the shortest form that reads back exactly.
void WriteBlendshapeCsv(const BlendshapeTrack& track, const std::string& path,
                        BlendshapeOrder order = BlendshapeOrder::kApple);

/// Writes JSON with "times", "names" (the order's), "weights" and "head".
void WriteBlendshapeJson(const BlendshapeTrack& track, const std::string& path,
                         BlendshapeOrder order = BlendshapeOrder::kApple);

}  // namespace rehearse::core
