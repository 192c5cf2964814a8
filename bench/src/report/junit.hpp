#pragma once
// junit.xml: one test case for "run completed" and one per check.
#include <string>
#include <vector>

#include "report/checks.hpp"

namespace hilbench::bench {

std::string junit_xml(const std::string& suite, const std::vector<CheckOutcome>& checks, const std::string& cause,
                      double wall_s);

// XML attribute text: & < > " escaped.
std::string xml_escape(const std::string& s);

}  // namespace hilbench::bench
