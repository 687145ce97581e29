// The usage examples of figure_spec/'s headers declare all they use
// (tools/header-examples).
