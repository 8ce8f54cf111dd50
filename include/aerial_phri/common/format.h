#pragma once
/**
 * @file format.h
 * @brief printf-style text for the core's messages (events, refusals): numbers with their units
 *        in one line, without iostream state. Longer results are cut at 767 characters.
 */
#include <string>

namespace aerial_phri {

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

}  // namespace aerial_phri
