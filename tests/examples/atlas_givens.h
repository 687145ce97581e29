// The names the usage examples of atlas/'s headers use without declaring
// them (tools/header-examples): the command line's entry point.
#ifndef ATLAS_TESTS_EXAMPLES_ATLAS_GIVENS_H_
#define ATLAS_TESTS_EXAMPLES_ATLAS_GIVENS_H_

namespace atlas_examples {

inline int Main(int, char**) { return 0; }

}  // namespace atlas_examples

#endif  // ATLAS_TESTS_EXAMPLES_ATLAS_GIVENS_H_
