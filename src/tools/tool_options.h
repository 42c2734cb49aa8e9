// The command line of the boost::program_options tools, read one way, because scripts and
// scripts/check_rosrun rely on it: --help prints the options on stdout and exits 0; a wrong
// option prints the reason and the options on stderr and exits with the tool's usage status
// (each tool documents its own: 1 or 2). ROS-free.
#pragma once

#include <boost/program_options.hpp>
#include <iostream>
#include <optional>
#include <string>

namespace pole_quad {
namespace tools {

// Prints "<tool>: <why>" and the options on stderr; returns `status`, for main to return.
inline int usageError(const std::string& tool, const std::string& why,
                      const boost::program_options::options_description& opts, int status) {
  std::cerr << tool << ": " << why << "\n" << opts;
  return status;
}

// Reads argv into *vm (and the variables the options are bound to). Returns the status main
// must exit with now: 0 after --help, `usage_status` after a wrong option; nothing when the
// tool goes on. Without `pos`, words that are no option are ignored, as
// po::parse_command_line does.
inline std::optional<int> parseCommandLine(
    int argc, char** argv, const std::string& tool,
    const boost::program_options::options_description& opts, int usage_status,
    boost::program_options::variables_map* vm,
    const boost::program_options::positional_options_description* pos = nullptr) {
  namespace po = boost::program_options;
  try {
    po::command_line_parser parser(argc, argv);
    parser.options(opts);
    if (pos) parser.positional(*pos);
    po::store(parser.run(), *vm);
    po::notify(*vm);
  } catch (const std::exception& e) {
    return usageError(tool, e.what(), opts, usage_status);
  }
  if (vm->count("help")) {
    std::cout << opts;
    return 0;
  }
  return std::nullopt;
}

}  // namespace tools
}  // namespace pole_quad
