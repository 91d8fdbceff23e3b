// make_test_model OUT.rgm [SEED]: writes a random-weight model of the default architecture
// for the CLI tests (the terminal's own shipped model comes from the trainer).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "model_fixtures.hpp"
#include "robogan/atomic_file.hpp"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: make_test_model OUT.rgm [SEED]\n");
    return 2;
  }
  const std::uint64_t seed = argc == 3 ? std::strtoull(argv[2], nullptr, 10) : 1;
  std::string err;
  if (!robogan::write_file_atomic(argv[1], robogan::model_file_bytes(robogan::testing::random_default_generator(seed)), &err)) {
    std::fprintf(stderr, "make_test_model: %s\n", err.c_str());
    return 1;
  }
  return 0;
}
