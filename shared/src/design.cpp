#include "robogan/design.hpp"

namespace robogan {

char module_letter(Module m) {
  switch (m) {
    case Module::kNone: return 'n';
    case Module::kLeg: return 'l';
    case Module::kWheel: return 'w';
    case Module::kLegWheel: return 'b';
  }
  return '?';
}

const char* module_name(Module m) {
  switch (m) {
    case Module::kNone: return "none";
    case Module::kLeg: return "leg";
    case Module::kWheel: return "wheel";
    case Module::kLegWheel: return "legwheel";
  }
  return "?";
}

static std::optional<Module> module_from_letter(char c) {
  switch (c) {
    case 'n': return Module::kNone;
    case 'l': return Module::kLeg;
    case 'w': return Module::kWheel;
    case 'b': return Module::kLegWheel;
    default: return std::nullopt;
  }
}

std::optional<Design> parse_design(std::string_view text, std::string* error) {
  Design d;
  bool ok = text.size() == kPortCount;
  for (std::size_t i = 0; ok && i < text.size(); ++i) {
    const auto m = module_from_letter(text[i]);
    if (!m) ok = false;
    else d.ports[i] = *m;
  }
  if (ok) return d;
  if (error) {
    *error = "design \"" + std::string(text) + "\": expected 6 letters from n, l, w, b";
  }
  return std::nullopt;
}

std::string to_string(const Design& d) {
  std::string s(kPortCount, ' ');
  for (int i = 0; i < kPortCount; ++i) s[static_cast<std::size_t>(i)] = module_letter(d.ports[static_cast<std::size_t>(i)]);
  return s;
}

Design mirror(const Design& d) {
  Design m;
  for (std::size_t i = 0; i < kPortCount; ++i) m.ports[i] = d.ports[(i + 3) % kPortCount];
  return m;
}

int canonical_mirror_index(const Design& d) {
  const int a = design_index(d);
  const int b = design_index(mirror(d));
  return a < b ? a : b;
}

std::array<int, kModuleTypeCount> module_counts(const Design& d) {
  std::array<int, kModuleTypeCount> counts{};
  for (Module m : d.ports) ++counts[static_cast<std::size_t>(m)];
  return counts;
}

bool satisfies_corner_rule(const Design& d) {
  for (std::size_t corner : {0u, 2u, 3u, 5u}) {
    if (d.ports[corner] == Module::kNone) return false;
  }
  return module_counts(d)[0] <= 2;
}

}  // namespace robogan
