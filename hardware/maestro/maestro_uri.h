#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace rehearse::hardware {

/// One Maestro on the line and the servos it drives: servos first_servo .. first_servo+count-1
/// of the table, on its channels 0 .. count-1.
struct MaestroBoard {
  int device = -1;  ///< Pololu device number (0 .. 127); -1 = the single board, compact protocol
  int first_servo = 0;  ///< index of its channel 0 in the servo table
  int count = 0;        ///< channels used (1 .. 24)
};

/// `maestro:PATH[?baud=N][&devices=D1,D2,...][&channels=N1,N2,...]` as given.
struct MaestroUri {
  std::string path;
  int baud = 115200;
  std::vector<int> devices;   ///< empty: one Maestro, compact protocol
  std::vector<int> channels;  ///< servos per device, in table order; empty: an even split
};

/// Parses a Maestro URI. Throws std::invalid_argument naming the URI, what was expected and
/// what was found (the serial part as ParseSerialUri does; device numbers outside 0 .. 127 or
/// repeated; channel counts outside 1 .. 24, or without devices, or not one per device).
MaestroUri ParseMaestroUri(std::string_view uri);

/// The boards that drive `servo_count` servos: one compact-protocol board without devices;
/// else one per device, each taking the next `channels[k]` servos of the table (default: an
/// even split, the first boards one more when it does not divide). Throws std::invalid_argument
/// naming `uri_text` when the counts do not add up to servo_count or a board gets more than 24
/// (or no) servos.
std::vector<MaestroBoard> MaestroBoardsFor(const MaestroUri& uri, const std::string& uri_text,
                                           size_t servo_count);

}  // namespace rehearse::hardware
