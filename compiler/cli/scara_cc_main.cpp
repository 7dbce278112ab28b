#include <iostream>

#include "compiler/cli/scara_cc.hpp"

int main(int argc, char** argv) { return scara::compiler::cli::run_scara_cc(argc, argv, std::cout, std::cerr); }
