#pragma once
/// \file Umbrella header of the STL layer: AST, parser, offline robustness, incremental monitor,
/// fragment (goal) extraction.

#include "lgsst/stl/ast.hpp"
#include "lgsst/stl/fragment.hpp"
#include "lgsst/stl/lexer.hpp"
#include "lgsst/stl/monitor.hpp"
#include "lgsst/stl/normalize.hpp"
#include "lgsst/stl/parser.hpp"
#include "lgsst/stl/robustness.hpp"
