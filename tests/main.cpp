// The one main() of lgsst_tests. Catch2 v3 brings its own through Catch2WithMain.
#ifndef LGSST_CATCH3
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
#endif
