#pragma once
// An opaque handle to a loaded TorchScript module, so that fseg's public headers never include
// LibTorch (only fseg's .cpp files do). Load one with fseg::loadScriptModule (loader.hpp).
#include <memory>
#include <stdexcept>
#include <string>

namespace unilips::fseg {

// A module whose inputs or outputs break its role's tensor contract (docs/fseg.md), or that
// raised while running. what() names the role and the module's origin (its file).
class ContractError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ScriptModule {
 public:
  struct Impl;  // defined in script_module_impl.hpp (LibTorch)
  ScriptModule() = default;
  explicit ScriptModule(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}

  bool empty() const { return !impl_; }
  // Where the module came from (its file), for messages.
  const std::string& origin() const;
  const std::shared_ptr<Impl>& impl() const { return impl_; }

 private:
  std::shared_ptr<Impl> impl_;
};

// LibTorch's intra-op thread count (at::set_num_threads), process-wide; n <= 0 leaves it as is.
void setTorchThreads(int n);
// LibTorch's current intra-op thread count (at::get_num_threads).
int torchThreads();

}  // namespace unilips::fseg
