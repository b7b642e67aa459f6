#include "element_browser.hpp"

#include <algorithm>
#include <cctype>

namespace plumbline::app {
namespace {

bool Passes(const InspectionColouring* colouring, ElementFilter filter, int element) {
  if (filter == ElementFilter::kAll) return true;
  const WindowColour* c = colouring ? FindWindowColour(*colouring, element) : nullptr;
  if (!c) return false;
  switch (filter) {
    case ElementFilter::kFlagged:
      return c->cls == DeviationClass::kOver;
    case ElementFilter::kMeasured:
      return c->cls != DeviationClass::kNotMeasured;
    case ElementFilter::kNotSeen:
      return c->cls == DeviationClass::kNotMeasured;
    case ElementFilter::kAll:
      break;
  }
  return true;
}

// Storeys in the IFC text's order, then the others by name, then kNoStorey.
std::vector<std::string> StoreyRank(const std::vector<std::string>& order,
                                    const std::map<std::string, std::string>& storey_by_guid) {
  std::vector<std::string> rank = order;
  for (const auto& [guid, storey] : storey_by_guid)
    if (std::find(rank.begin(), rank.end(), storey) == rank.end()) rank.push_back(storey);
  std::sort(rank.begin() + static_cast<std::ptrdiff_t>(order.size()), rank.end());
  rank.push_back(kNoStorey);
  return rank;
}

}  // namespace

const char* ElementFilterName(ElementFilter f) {
  switch (f) {
    case ElementFilter::kAll:
      return "all";
    case ElementFilter::kFlagged:
      return "flagged";
    case ElementFilter::kMeasured:
      return "measured";
    case ElementFilter::kNotSeen:
      return "not_seen";
  }
  return "?";
}

std::optional<ElementFilter> ElementFilterFromName(const std::string& name) {
  for (ElementFilter f : {ElementFilter::kAll, ElementFilter::kFlagged, ElementFilter::kMeasured,
                          ElementFilter::kNotSeen})
    if (name == ElementFilterName(f)) return f;
  return std::nullopt;
}

bool ContainsIgnoringCase(const std::string& text, const std::string& part) {
  if (part.empty()) return true;
  const auto same = [](char a, char b) {
    return std::tolower(static_cast<unsigned char>(a)) ==
           std::tolower(static_cast<unsigned char>(b));
  };
  return std::search(text.begin(), text.end(), part.begin(), part.end(), same) != text.end();
}

ElementStoreys StoreysOf(const IfcTextFacts& facts) {
  ElementStoreys out;
  for (const auto& [guid, product] : facts.products)
    if (!product.storey.empty()) out.by_guid[guid] = product.storey;
  for (const IfcTextFacts::Storey& storey : facts.storeys) out.order.push_back(storey.name);
  return out;
}

std::vector<ElementGroup> GroupElements(const CadModel& cad,
                                        const std::map<std::string, std::string>& storey_by_guid,
                                        const std::vector<std::string>& storey_order,
                                        const InspectionColouring* colouring, ElementFilter filter,
                                        const std::string& search) {
  // (storey rank, type) -> elements; a map keeps the groups in that order.
  const std::vector<std::string> rank = StoreyRank(storey_order, storey_by_guid);
  std::map<std::pair<std::size_t, std::string>, std::vector<int>> grouped;
  for (std::size_t i = 0; i < cad.elements.size(); ++i) {
    const CadElement& e = cad.elements[i];
    const int element = static_cast<int>(i);
    if (!Passes(colouring, filter, element)) continue;
    if (!ContainsIgnoringCase(e.name, search) && !ContainsIgnoringCase(e.guid, search)) continue;
    const auto storey = storey_by_guid.find(e.guid);
    const std::string& name = storey == storey_by_guid.end() ? kNoStorey : storey->second;
    const std::size_t r = std::find(rank.begin(), rank.end(), name) - rank.begin();
    grouped[{r, e.type.empty() ? std::string("untyped") : e.type}].push_back(element);
  }
  std::vector<ElementGroup> out;
  for (auto& [key, elements] : grouped)
    out.push_back({rank[key.first], key.second, std::move(elements)});
  return out;
}

}  // namespace plumbline::app
