#pragma once
/// \file The one place lgsst includes <nanoflann.hpp> (docs/architecture.md, layering): Debian's 1.4.3 header
/// trips GCC 12's -Wmaybe-uninitialized (copying an index whose root_bbox is unset) under -O2/-O3 -Werror, so
/// the include is fenced with the warnings it is known to raise. Version-dependent spellings live here too.

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#if !defined(__clang__)  // GCC-only warnings: clang rejects unknown ones under -Werror
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wclass-memaccess"
#endif
#endif

#include <nanoflann.hpp>

#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#ifndef NANOFLANN_VERSION
#error "lgsst needs nanoflann (NANOFLANN_VERSION undefined)"
#endif

namespace lgsst::spatial::detail {

#if NANOFLANN_VERSION >= 0x150
/// Search parameters type (renamed in nanoflann 1.5.0).
using SearchParams = nanoflann::SearchParameters;
#else
/// Search parameters type (renamed in nanoflann 1.5.0).
using SearchParams = nanoflann::SearchParams;
#endif

}  // namespace lgsst::spatial::detail
