// The fuzz targets without libFuzzer: each file of the folders (or files) given is run through
// the target's LLVMFuzzerTestOneInput once, in the sanitizer build (gcc, ASan + UBSan). So the
// checked-in seeds and every input a fuzzer once found are a regression test of the suite,
// without clang's build of the libraries for libFuzzer (scripts/fuzz.sh fuzzes for real).
// A violated invariant or a sanitizer report aborts, as under libFuzzer.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

std::string contents(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::filesystem::path> inputs;
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path given(argv[i]);
    if (std::filesystem::is_directory(given)) {
      for (const auto& entry : std::filesystem::directory_iterator(given))
        if (entry.is_regular_file()) inputs.push_back(entry.path());
    } else if (std::filesystem::is_regular_file(given)) {
      inputs.push_back(given);
    } else {
      std::fprintf(stderr, "%s: no such file or folder\n", argv[i]);
      return 2;
    }
  }
  if (inputs.empty()) {
    std::fprintf(stderr, "usage: %s FOLDER|FILE...: no inputs given\n", argv[0]);
    return 2;
  }
  for (const auto& path : inputs) {
    // Printed first: should an input abort, the last line names it.
    std::printf("%s\n", path.c_str());
    std::fflush(stdout);
    const std::string bytes = contents(path);
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
  std::printf("%zu inputs, no findings\n", inputs.size());
  return 0;
}
