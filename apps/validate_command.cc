// `rehearse validate`: the batch safety gate (wired once the physics checks exist).
#include "apps/commands.h"

namespace rehearse::apps {
void AddValidateCommand(CLI::App& /*app*/) {}
}  // namespace rehearse::apps
