// Prints the text summary of a run file (tests/golden/run_summary.h): how the golden replays'
// *_run.txt files are made (tests/golden/README.md).
#include "golden/run_summary.h"

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: golden_summary RUN.h5 > SUMMARY.txt\n");
    return 2;
  }
  const auto entries = depostress::testing::summarize_run_file(argv[1]);
  if (entries.empty()) {
    std::fprintf(stderr, "error: %s:0: (input): cannot open as an HDF5 file, or it holds nothing\n", argv[1]);
    return 2;
  }
  std::fputs(depostress::testing::summary_text(entries).c_str(), stdout);
  return 0;
}
