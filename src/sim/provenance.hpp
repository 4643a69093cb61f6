#pragma once
// Where a result came from (issue 18): summary.json carries the run id, when
// the run started and when the summary was written (UTC), the host, the
// command line, the dfmdem version and the git commit it was built from.
#include <string>

namespace dfmdem {

// The command line of this process (set by the CLI; empty in a host program).
void set_command_line(int argc, const char* const* argv);
const std::string& command_line();
std::string utc_now();   // "2026-12-24T21:30:05Z"
std::string host_name();

}  // namespace dfmdem
