// Replays inputs through a fuzz target in builds without libFuzzer: every file given, and every
// file in every directory given, in sorted order. ctest runs each target on its regression
// inputs (fuzz/regressions/<target>/: every input that ever crashed it) and its committed seeds
// (fuzz/seeds/<target>/). A bug shows as an uncaught exception (abort) or a sanitizer report.
//
//   fuzz_<target> [--mutate SECONDS] [--seed N] FILE|DIR...
//
// --mutate: afterwards, for SECONDS, random mutations of those inputs (byte flips, inserted,
// deleted and repeated ranges, truncation; seeded, so a run can be repeated) — a blind fuzzer
// for machines without clang's libFuzzer. Every failing input is written to
// ./mutation-crash-<n> before it runs. Exit 0 when all ran, 1 when no input was found.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes mutate(Bytes b, std::mt19937_64& rng) {
  auto pick = [&](std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(rng() % n); };
  const int edits = 1 + static_cast<int>(rng() % 8);
  for (int e = 0; e < edits; ++e) {
    switch (rng() % 6) {
      case 0:  // flip bits of one byte
        if (!b.empty()) b[pick(b.size())] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
        break;
      case 1:  // set a byte to an interesting value
        if (!b.empty()) {
          static const std::uint8_t v[] = {0,   1,   0x7f, 0x80, 0xff, '0',
                                           '9', '-', '"',  '{',  '}',  ' '};
          b[pick(b.size())] = v[rng() % sizeof v];
        }
        break;
      case 2: {  // insert random bytes
        const std::size_t at = pick(b.size() + 1), n = 1 + pick(16);
        Bytes ins(n);
        for (auto& x : ins) x = static_cast<std::uint8_t>(rng());
        b.insert(b.begin() + static_cast<long>(at), ins.begin(), ins.end());
        break;
      }
      case 3: {  // delete a range
        if (b.empty()) break;
        const std::size_t at = pick(b.size()), n = std::min(b.size() - at, 1 + pick(64));
        b.erase(b.begin() + static_cast<long>(at), b.begin() + static_cast<long>(at + n));
        break;
      }
      case 4: {  // repeat a range
        if (b.empty() || b.size() > (1u << 22)) break;
        const std::size_t at = pick(b.size()), n = std::min(b.size() - at, 1 + pick(256));
        const Bytes chunk(b.begin() + static_cast<long>(at), b.begin() + static_cast<long>(at + n));
        b.insert(b.begin() + static_cast<long>(pick(b.size() + 1)), chunk.begin(), chunk.end());
        break;
      }
      default:  // truncate
        b.resize(pick(b.size() + 1));
    }
  }
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  double mutate_seconds = 0;
  std::uint64_t seed = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--mutate" && i + 1 < argc) {
      mutate_seconds = std::atof(argv[++i]);
      continue;
    }
    if (a == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
      continue;
    }
    std::error_code ec;
    if (fs::is_directory(a, ec)) {
      for (const auto& e : fs::directory_iterator(a))
        if (e.is_regular_file() && e.path().filename().string()[0] != '.')
          files.push_back(e.path());
    } else if (fs::is_regular_file(a, ec)) {
      files.push_back(a);
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::fprintf(stderr, "%s: no input files in the arguments\n", argv[0]);
    return 1;
  }
  std::vector<Bytes> inputs;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    inputs.emplace_back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::fprintf(stderr, "running %s (%zu bytes)\n", f.c_str(), inputs.back().size());
    LLVMFuzzerTestOneInput(inputs.back().data(), inputs.back().size());
  }
  std::fprintf(stderr, "%zu inputs ran without a bug\n", files.size());
  if (mutate_seconds <= 0) return 0;
  std::mt19937_64 rng(seed);
  const auto until =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(mutate_seconds);
  long runs = 0;
  while (std::chrono::steady_clock::now() < until) {
    const Bytes m = mutate(inputs[rng() % inputs.size()], rng);
    {  // kept until it has run: a crash leaves the input behind
      std::ofstream out("mutation-crash-" + std::to_string(seed), std::ios::binary);
      out.write(reinterpret_cast<const char*>(m.data()), static_cast<std::streamsize>(m.size()));
    }
    LLVMFuzzerTestOneInput(m.data(), m.size());
    ++runs;
  }
  std::remove(("mutation-crash-" + std::to_string(seed)).c_str());
  std::fprintf(stderr, "%ld mutated inputs (seed %llu, %.0f s) ran without a bug\n", runs,
               static_cast<unsigned long long>(seed), mutate_seconds);
  return 0;
}
