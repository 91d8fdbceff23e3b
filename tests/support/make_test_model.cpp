// make_test_model OUT.rgm [SEED] [--tiny | --conditioned | --head]: writes a random-weight model
// of the default architecture (or the tiny one of the fuzzing seeds, or the default one
// conditioned on the module inventory, or with a performance head) for the CLI and fuzz tests;
// the shipped model comes from the trainer.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "model_fixtures.hpp"
#include "robogan/atomic_file.hpp"

int main(int argc, char** argv) {
  const std::string kind = argc >= 2 ? argv[argc - 1] : "";
  const bool tiny = kind == "--tiny", conditioned = kind == "--conditioned", head = kind == "--head";
  if (tiny || conditioned || head) --argc;
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: make_test_model OUT.rgm [SEED] [--tiny | --conditioned | --head]\n");
    return 2;
  }
  const std::uint64_t seed = argc == 3 ? std::strtoull(argv[2], nullptr, 10) : 1;
  const robogan::GeneratorWeights g = tiny          ? robogan::testing::random_tiny_generator(seed)
                                      : conditioned ? robogan::testing::random_conditioned_generator(seed)
                                      : head        ? robogan::testing::random_headed_generator(seed)
                                                    : robogan::testing::random_default_generator(seed);
  std::string err;
  if (!robogan::write_file_atomic(argv[1], robogan::model_file_bytes(g), &err)) {
    std::fprintf(stderr, "make_test_model: %s\n", err.c_str());
    return 1;
  }
  return 0;
}
