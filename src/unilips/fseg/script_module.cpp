#include <ATen/Parallel.h>

#include <sstream>

#include "unilips/fseg/script_module_impl.hpp"

namespace unilips::fseg {

const std::string& ScriptModule::origin() const {
  static const std::string kNone = "<no module>";
  return impl_ ? impl_->origin : kNone;
}

void setTorchThreads(int n) {
  if (n > 0) at::set_num_threads(n);
}

int torchThreads() {
  return at::get_num_threads();
}

namespace detail {

torch::Tensor imageTensor(const cv::Mat& rgb) {
  CV_Assert(rgb.type() == CV_8UC3);
  cv::Mat c = rgb.isContinuous() ? rgb : rgb.clone();
  return torch::from_blob(c.data, {1, c.rows, c.cols, 3}, torch::kUInt8)
      .permute({0, 3, 1, 2})
      .to(torch::kFloat32)
      .div_(255.0f)
      .contiguous();
}

void contractError(const ScriptModule& m, const char* role, const std::string& problem) {
  throw ContractError(std::string(role) + " (" + m.origin() + "): " + problem);
}

c10::IValue runForward(const ScriptModule& m, const char* role, std::vector<c10::IValue> inputs) {
  if (m.empty()) contractError(m, role, "no module loaded");
  try {
    torch::NoGradGuard no_grad;
    return m.impl()->module.forward(std::move(inputs));
  } catch (const c10::Error& e) {
    contractError(m, role, std::string("forward() failed: ") + e.what_without_backtrace());
  }
}

torch::Tensor tensorOutput(const ScriptModule& m, const char* role, const c10::IValue& out) {
  if (!out.isTensor())
    contractError(m, role, "forward() returned " + out.tagKind() + ", not a Tensor");
  return out.toTensor();
}

std::string describe(const torch::Tensor& t) {
  std::ostringstream s;
  s << t.sizes() << " " << c10::toString(t.scalar_type());
  return s.str();
}

}  // namespace detail
}  // namespace unilips::fseg
