// topomatch: retrieval of deformable 3D models (Tam, Lau & Ngo, CGI 2004).
#include "allocator.hpp"
#include "cli.hpp"

int main(int argc, char** argv) {
  topomatch::cli::prefer_huge_page_heaps(argc, argv);
  return topomatch::cli::run_command_line(argc, argv);
}
