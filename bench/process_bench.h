// Whole-process timings: sss-explorer as a script calls it (start-up, compute, CSV, exit)
// beside the scipy peer (bench/scipy_peer.py) in a warm interpreter.
#pragma once

#include <string>

namespace sss::bench {

// The README's process-bench section: `--help` and `profile` at 1024, 16384 and 65536
// samples over the whole sphere for Skin1 red at three radii, medians of `runs` processes
// (fewer for the long ones), with the peer's medians and the targets.
std::string process_table(const std::string& explorer, const std::string& python,
                          const std::string& peer_script, int runs);

}  // namespace sss::bench
