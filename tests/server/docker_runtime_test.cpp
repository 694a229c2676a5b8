// There is no Docker engine here, so the image is checked by what can be read:
// every shared library the built binary loads comes from a package that the
// runtime stage installs, and the build stage runs the Makefile's own commands.
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cstdio>
#include <memory>
#include <set>
#include <sstream>
#include <string>

using namespace topomatch::testing;

namespace {

std::string command_output(const std::string& command) {
  std::unique_ptr<FILE, decltype(&pclose)> pipe(popen(command.c_str(), "r"), &pclose);
  REQUIRE(pipe);
  std::string out;
  std::array<char, 4096> buffer{};
  while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe.get())) out.append(buffer.data(), n);
  return out;
}

std::set<std::string> package_list(const std::string& text) {
  std::set<std::string> packages;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    auto start = line.find_first_not_of(" \t");
    if (start == std::string::npos || line[start] == '#') continue;
    packages.insert(line.substr(start, line.find_first_of(" \t#", start) - start));
  }
  return packages;
}

}  // namespace

TEST_CASE("the runtime image installs the package of every library the binary loads", "[server][docker]") {
  if (TOPOMATCH_SANITIZED) {
    WARN("SKIPPED: a sanitizer build links libasan/libubsan; the image ships the Release build");
    return;
  }
  if (command_output("command -v ldd dpkg-query >/dev/null 2>&1 && echo yes").empty()) {
    WARN("SKIPPED: needs ldd and dpkg (a Debian machine)");
    return;
  }
  const auto runtime = package_list(read_file(source_dir() / "docker" / "packages-runtime.txt"));
  // In every Debian base image, so the runtime list need not name them.
  const std::set<std::string> base = {"libc6", "libgcc-s1", "libstdc++6"};

  const std::string libs = command_output("ldd " + topomatch_binary().string() + " | awk '$3 ~ /^\\// {print $3}'");
  REQUIRE_FALSE(libs.empty());
  std::istringstream paths(libs);
  int checked = 0;
  for (std::string path; std::getline(paths, path);) {
    // dpkg records either the path ldd prints or, after usrmerge, the resolved one.
    std::string owner = command_output("{ dpkg-query -S " + path + " || dpkg-query -S \"$(readlink -f " + path +
                                       ")\"; } 2>/dev/null | head -n1 | cut -d: -f1");
    while (!owner.empty() && (owner.back() == '\n' || owner.back() == ' ')) owner.pop_back();
    INFO(path << " comes from package '" << owner << "'");
    REQUIRE_FALSE(owner.empty());
    CHECK((base.count(owner) == 1 || runtime.count(owner) == 1));
    ++checked;
  }
  CHECK(checked >= 5);  // sqlite, gmp, mpfr, spdlog, fmt at the least
}

// The image itself is built and run by `make image-test` (docker/image-test.sh,
// in .ci/run); this only ties the Dockerfile to the lists `make setup` reads.
TEST_CASE("the Dockerfile installs the package list make setup installs, and embeds the page", "[server][docker]") {
  const std::string dockerfile = read_file(source_dir() / "docker" / "Dockerfile");
  CHECK(dockerfile.find("./.ci/install-packages docker/packages-build.txt") != std::string::npos);
  CHECK(dockerfile.find("packages-test.txt") == std::string::npos);  // no test-only package in the image's build
  CHECK(dockerfile.find("packages-runtime.txt") != std::string::npos);
  CHECK(dockerfile.find("-DTOPOMATCH_REQUIRE_WEB=ON") != std::string::npos);  // never an image without its page
  const std::string makefile = read_file(source_dir() / "Makefile");
  CHECK(makefile.find("./.ci/install-packages docker/packages-build.txt docker/packages-test.txt") != std::string::npos);
}
