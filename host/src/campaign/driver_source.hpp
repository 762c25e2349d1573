// The text of driver/obsctl_campaign_driver.c, embedded at build time (CMakeLists.txt) so
// obsctl compiles it for any spec without the source tree.
#pragma once

namespace obsctl::campaign {

const char* campaignDriverSource();

}  // namespace obsctl::campaign
