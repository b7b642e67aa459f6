// What a synthetic site's ground truth says a keyframe shows (issue 12): which windows its true
// pose shows whole, and the clicks an engineer would make from that truth. Evaluation only: the
// product never reads ground truth.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "plumbline/inputs/site.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

// Per site.windows entry: whether some keyframe's true pose shows the as-built window whole — its
// four corners and centre project inside the image, each unoccluded in the as-built scene.
Result<std::vector<bool>> WindowsSeenWhole(const Site& site);
// The same per keyframe: [window][site keyframe] (site.windows, site.keyframes order).
Result<std::vector<std::vector<bool>>> WindowsSeenWholeBy(const Site& site);

// The clicks an engineer would make in one keyframe (named by its image file name): the design
// corners of the window its true pose shows whole nearest the image centre (one built as designed
// when there is one, as the engineer registers on an element built to plan), and that window's
// as-built corners projected through the true pose, with the site's click noise (seeded).
// For placing a group of keyframes with clicks of its own where the site's clicks are elsewhere.
Result<SiteClicks> ClicksFromTruth(const Site& site, const std::string& image, std::uint64_t seed);

}  // namespace plumbline
