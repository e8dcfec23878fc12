#include "livecanvas/cancel.h"

namespace livecanvas {
namespace {
thread_local const CancelFlag* t_current = nullptr;
}  // namespace

const CancelFlag* current_cancel_flag() { return t_current; }

CancelScope::CancelScope(const CancelFlag* flag) : previous_(t_current) { t_current = flag; }
CancelScope::~CancelScope() { t_current = previous_; }

}  // namespace livecanvas
