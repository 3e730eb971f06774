// The view's page files (page.html, page.css, page.js beside this header), compiled into the
// library by embed.cmake.
#pragma once

#include <string>
#include <string_view>

namespace animcurve::view_page {

// The text of the page file `name` ("page.js"), or "" for a name that is not one.
std::string file(std::string_view name);

}  // namespace animcurve::view_page
