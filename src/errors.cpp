// The error classes are header-only; this unit anchors the balloon_core library.
#include "balloon/errors.hpp"

namespace balloon {
namespace detail {
// Keeps the vtables of the hierarchy in one object file.
void anchor_errors() {}
}  // namespace detail
}  // namespace balloon
