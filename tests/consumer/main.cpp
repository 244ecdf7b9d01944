// Builds against the installed package only: find_package(redmill CONFIG) and redmill::modal.
#include <iostream>

#include "modal/campaign_io.hpp"
#include "modal/version.hpp"

int main() {
  redmill::Campaign campaign;
  campaign.info.title = "consumer";
  const auto summary = redmill::summarize(campaign);
  std::cout << "redmill " << redmill::version() << ", " << summary.postures << " postures\n";
  return summary.postures == 0 ? 0 : 1;
}
