#include "eval_output.hpp"

#include <cstdio>
#include <sstream>

namespace topomatch::cli {

namespace {

std::string fixed(double x, int digits = 4) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

std::string xml_escaped(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

void csv_row(std::ostringstream& out, const std::string& method, const std::string& label, const RetrievalMetrics& m) {
  out << method << ',' << label;
  for (double x : {m.nn, m.ft, m.st, m.e, m.dcg, m.map, m.p_at_r1}) out << ',' << fixed(x);
  out << '\n';
}

}  // namespace

std::string metrics_csv(const std::vector<MethodResult>& results) {
  std::ostringstream out;
  out << "method,class,nn,ft,st,e,dcg,map,p_at_r1\n";
  for (const auto& r : results) csv_row(out, r.method, "all", r.overall);
  for (const auto& r : results)
    for (const auto& [label, m] : r.per_class) csv_row(out, r.method, label, m);
  return out.str();
}

std::string pr_svg(const std::vector<MethodResult>& results, const std::string& title) {
  // Plot area of 500 x 400 px inside margins for the tick labels and titles.
  constexpr double left = 70, top = 50, width = 500, height = 400;
  constexpr const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"};
  auto x_of = [&](double recall) { return left + recall * width; };
  auto y_of = [&](double precision) { return top + (1.0 - precision) * height; };
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"640\" height=\"520\" viewBox=\"0 0 640 520\" "
       "font-family=\"sans-serif\" font-size=\"13\">\n"
    << "<rect width=\"640\" height=\"520\" fill=\"white\"/>\n"
    << "<text x=\"" << left + width / 2 << "\" y=\"28\" text-anchor=\"middle\" font-size=\"16\">"
    << xml_escaped(title) << "</text>\n";
  for (int i = 0; i <= 10; ++i) {
    const double t = i / 10.0;
    s << "<line x1=\"" << x_of(t) << "\" y1=\"" << top << "\" x2=\"" << x_of(t) << "\" y2=\"" << top + height
      << "\" stroke=\"#ddd\"/>\n"
      << "<line x1=\"" << left << "\" y1=\"" << y_of(t) << "\" x2=\"" << left + width << "\" y2=\"" << y_of(t)
      << "\" stroke=\"#ddd\"/>\n"
      << "<text x=\"" << x_of(t) << "\" y=\"" << top + height + 18 << "\" text-anchor=\"middle\">" << fixed(t, 1)
      << "</text>\n"
      << "<text x=\"" << left - 8 << "\" y=\"" << y_of(t) + 4 << "\" text-anchor=\"end\">" << fixed(t, 1)
      << "</text>\n";
  }
  s << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << width << "\" height=\"" << height
    << "\" fill=\"none\" stroke=\"black\"/>\n"
    << "<text x=\"" << left + width / 2 << "\" y=\"" << top + height + 40 << "\" text-anchor=\"middle\">Recall</text>\n"
    << "<text x=\"20\" y=\"" << top + height / 2 << "\" text-anchor=\"middle\" transform=\"rotate(-90 20 "
    << top + height / 2 << ")\">Precision</text>\n";
  // Legend in the upper right, where precision-recall curves rarely pass, on
  // a white box so that a curve under it does not hide the text.
  s << "<rect x=\"" << left + width - 250 << "\" y=\"" << top + 6 << "\" width=\"244\" height=\""
    << 22.0 * static_cast<double>(results.size()) + 6 << "\" fill=\"white\" fill-opacity=\"0.85\" stroke=\"#999\"/>\n";
  for (std::size_t k = 0; k < results.size(); ++k) {
    const char* colour = colours[k % std::size(colours)];
    const RetrievalMetrics& m = results[k].overall;
    s << "<polyline fill=\"none\" stroke=\"" << colour << "\" stroke-width=\"2\" points=\"";
    for (std::size_t i = 0; i < pr_levels; ++i)
      s << fixed(x_of(static_cast<double>(i) / (pr_levels - 1)), 1) << ',' << fixed(y_of(m.precision[i]), 1) << ' ';
    s << "\"/>\n";
    for (std::size_t i = 0; i < pr_levels; ++i)
      s << "<circle cx=\"" << fixed(x_of(static_cast<double>(i) / (pr_levels - 1)), 1) << "\" cy=\""
        << fixed(y_of(m.precision[i]), 1) << "\" r=\"2.5\" fill=\"" << colour << "\"/>\n";
    const double ly = top + 20 + 22.0 * static_cast<double>(k);
    s << "<line x1=\"" << left + width - 240 << "\" y1=\"" << ly << "\" x2=\"" << left + width - 210 << "\" y2=\"" << ly
      << "\" stroke=\"" << colour << "\" stroke-width=\"3\"/>\n"
      << "<text x=\"" << left + width - 202 << "\" y=\"" << ly + 4 << "\">" << xml_escaped(results[k].method)
      << " (P@R1 " << fixed(m.p_at_r1, 2) << ", mAP " << fixed(m.map, 2) << ")</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace topomatch::cli
