// run: the source commit this binary was built from, recorded in every run's run.json.
#pragma once

namespace cfgail::run {

// `git describe --always --dirty` of the source tree at build time ("unknown" outside git).
const char* BuildCommit();

}  // namespace cfgail::run
