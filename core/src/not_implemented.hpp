// Temporary scaffolding while the modules are written in parallel; every use
// is replaced before the owning issue is closed (grep for TOPOMATCH_TODO_IMPL).
#pragma once
#include <stdexcept>
#define TOPOMATCH_TODO_IMPL(what) throw std::logic_error("not implemented yet: " what)
