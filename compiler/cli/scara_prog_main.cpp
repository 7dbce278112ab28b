#include <iostream>

#include "compiler/cli/scara_prog.hpp"

int main(int argc, char** argv) { return scara::compiler::cli::run_scara_prog(argc, argv, std::cout, std::cerr); }
