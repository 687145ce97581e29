// The usage examples of files/'s headers declare all they use
// (tools/header-examples).
