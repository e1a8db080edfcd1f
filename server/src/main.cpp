#include <iostream>
#include <string>
#include <vector>

#include "hem_server/cli.hpp"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return hem::server::run_cli(args, std::cout, std::cerr);
}
