#include "unilips/fseg/captioner.hpp"

#include "unilips/fseg/script_module_impl.hpp"

namespace unilips::fseg {

std::string Captioner::caption(const cv::Mat& rgb) const {
  static constexpr const char* kRole = "captioner";
  const auto out = detail::runForward(module_, kRole, {detail::imageTensor(rgb)});
  if (out.isString()) return out.toStringRef();
  if (out.isList()) {
    std::string joined;
    for (const auto& w : out.toListRef()) {
      if (!w.isString()) detail::contractError(module_, kRole, "returned a list of non-strings");
      joined += (joined.empty() ? "" : ", ") + w.toStringRef();
    }
    return joined;
  }
  detail::contractError(module_, kRole, "returned " + out.tagKind() + ", not str or List[str]");
}

}  // namespace unilips::fseg
