// SPDX-License-Identifier: Apache-2.0
// The page is the template (page.html) with its data and three.js written in: the modules as
// base64 data: URLs behind an import map, so that nothing is fetched.
#include "adom/view_page.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <string_view>

#include "adom/render.h"
#include "view/view_assets.h"

namespace adom {
namespace {

std::string base64(std::string_view in) {
  static const char* const kDigits =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (size_t i = 0; i < in.size(); i += 3) {
    const size_t n = std::min<size_t>(3, in.size() - i);
    uint32_t v = 0;
    for (size_t k = 0; k < 3; ++k)
      v = (v << 8) | (k < n ? static_cast<unsigned char>(in[i + k]) : 0u);
    for (size_t k = 0; k < 4; ++k) out += k <= n ? kDigits[(v >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

// A JSON number (finite doubles only reach here: scenes are validated).
std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", std::isfinite(x) ? x : 0.0);
  return buf;
}

std::string vec(const Eigen::Vector3d& v) {
  return "[" + num(v.x()) + "," + num(v.y()) + "," + num(v.z()) + "]";
}

// Text inside a <script> block and a JSON string: quotes, backslashes, controls and '<' escaped.
std::string text(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\')
      out += '\\', out += c;
    else if (c == '<')
      out += "\\u003c";
    else if (static_cast<unsigned char>(c) < 0x20)
      out += ' ';
    else
      out += c;
  }
  return out + "\"";
}

std::string box_json(const Box& b) {
  const Eigen::Quaterniond& q = b.orientation;
  return "{\"id\":" + std::to_string(b.id) + ",\"p\":" + vec(b.position) + ",\"q\":[" + num(q.w()) +
         "," + num(q.x()) + "," + num(q.y()) + "," + num(q.z()) + "]";
}

std::string data_json(const PageContent& c) {
  std::string j = "{\"title\":" + text(c.title) + ",\"boxes\":[";
  for (size_t i = 0; i < c.scene.boxes.size(); ++i) {
    const Box& b = c.scene.boxes[i];
    const Rgb colour = illustration_colour(static_cast<int>(i));
    char hex[8];
    std::snprintf(hex, sizeof hex, "#%02x%02x%02x", colour[0], colour[1], colour[2]);
    j += (i ? "," : "") + box_json(b) + ",\"size\":" + vec(b.size) + ",\"colour\":\"" + hex + "\"}";
  }
  j += "],\"ranks\":{";
  bool first = true;
  for (const auto& [id, rank] : c.ranks)
    j += (first ? "" : ",") + std::string("\"") + std::to_string(id) + "\":" + num(rank),
        first = false;
  j += "},\"rankUnit\":" + text(c.rank_unit) +
       ",\"higherWins\":" + (c.higher_wins ? "true" : "false") +
       ",\"selected\":" + (c.selected ? std::to_string(*c.selected) : "null") +
       ",\"direction\":" + (c.direction ? vec(*c.direction) : "null") +
       ",\"unknown\":{\"resolution\":" + num(c.unknown_resolution) + ",\"cells\":[";
  for (size_t i = 0; i < c.unknown_cells.size(); ++i) j += (i ? "," : "") + vec(c.unknown_cells[i]);
  j += "]},\"removed\":" + std::to_string(c.removed) + ",\"frames\":[";
  for (size_t k = 0; k < c.frames.size(); ++k) {
    j += (k ? "," : "") + std::string("{\"t\":") + num(c.frames[k].sim_time) + ",\"boxes\":[";
    for (size_t i = 0; i < c.frames[k].boxes.size(); ++i)
      j += (i ? "," : "") + box_json(c.frames[k].boxes[i]) + "}";
    j += "],\"gone\":[";
    for (size_t i = 0; i < c.frames[k].gone.size(); ++i)
      j += (i ? "," : "") + std::to_string(c.frames[k].gone[i]);
    j += "],\"label\":" + text(c.frames[k].label) + "}";
  }
  return j + "],\"clearing\":" + (c.clearing ? "true" : "false") + "}";
}

// Text inside an HTML element: the five characters markup is made of, escaped.
std::string html_text(const std::string& s) {
  static const std::map<char, const char*> kEntities = {
      {'&', "&amp;"}, {'<', "&lt;"}, {'>', "&gt;"}, {'"', "&quot;"}, {'\'', "&#39;"}};
  std::string out;
  for (const char c : s) {
    const auto it = kEntities.find(c);
    if (it != kEntities.end())
      out += it->second;
    else
      out += c;
  }
  return out;
}

// The template with each %ADOM_NAME% token replaced, in one pass over the template only: what is
// written in is never read for tokens again (a path holding "%ADOM_DATA%" stays text).
std::string fill(std::string_view page, const std::map<std::string, std::string>& values) {
  std::string out;
  for (size_t at = 0; at < page.size();) {
    const size_t start = page.find("%ADOM_", at);
    const size_t end = start == std::string_view::npos ? start : page.find('%', start + 1);
    if (end == std::string_view::npos) {
      out.append(page.substr(at));
      break;
    }
    const auto it = values.find(std::string(page.substr(start, end + 1 - start)));
    out.append(page.substr(at, start - at));
    out.append(it != values.end() ? it->second : std::string(page.substr(start, end + 1 - start)));
    at = end + 1;
  }
  return out;
}

}  // namespace

std::string view_page(const PageContent& content) {
  const std::string importmap =
      "<script type=\"importmap\">{\"imports\":{\"three\":\"data:text/javascript;base64," +
      base64(view::kThreeModule) +
      "\",\"three/addons/controls/OrbitControls.js\":\"data:text/javascript;base64," +
      base64(view::kOrbitControls) + "\"}}</script>";
  return fill(view::kPageTemplate, {{"%ADOM_TITLE%", html_text(content.title)},
                                    {"%ADOM_IMPORTMAP%", importmap},
                                    {"%ADOM_DATA%", data_json(content)}});
}

}  // namespace adom
