#include "replicate/reanalysis.hpp"

#include <algorithm>
#include <map>
#include <set>

#include "core/error.hpp"

namespace rlrepro::replicate {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> sorted_subfolders(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_directory()) names.push_back(it->path().filename().string());
  if (ec) fail("reanalyze: cannot list ", dir.string(), ": ", ec.message());
  std::sort(names.begin(), names.end());
  return names;
}

bool is_empty_or_absent(const fs::path& dir) {
  std::error_code ec;
  return !fs::exists(dir, ec) || fs::is_empty(dir, ec);
}

}  // namespace

std::vector<std::pair<std::string, std::string>> reanalyze_archives(const EnginePaths& paths,
                                                                    const ReanalysisOptions& o,
                                                                    const CheckRunner& checks, std::ostream& out) {
  if (!fs::is_directory(o.archive)) fail("reanalyze: no run archive at ", o.archive.string());
  if (!is_empty_or_absent(paths.results))
    fail("reanalyze: the results folder ", paths.results.string(),
         " is not empty; give an empty one (--results-dir), so that no earlier result enters the reports");
  const std::vector<std::string> papers = list_papers(paths.source);
  std::map<std::string, Reference> refs;  // each paper loaded once
  std::vector<std::pair<std::string, std::string>> done;  // (paper, budget)
  for (const std::string& budget : sorted_subfolders(o.archive)) {
    if (o.budget && budget != *o.budget) continue;
    for (const std::string& paper : sorted_subfolders(o.archive / budget)) {
      const fs::path folder = o.archive / budget / paper;
      if (std::find(papers.begin(), papers.end(), paper) == papers.end())
        fail("reanalyze: archive folder ", folder.string(), " names no paper; papers: ", join(papers));
      if (!refs.count(paper)) refs.emplace(paper, load_paper(paths, paper));
      if (!refs.at(paper).has_budget(budget))
        fail("reanalyze: archive folder ", folder.string(), " names no budget of ", paper);
      if (sorted_subfolders(folder).empty()) fail("reanalyze: archive folder ", folder.string(), " holds no run");
      done.emplace_back(paper, budget);
    }
  }
  if (done.empty())
    fail("reanalyze: nothing archived under ", o.archive.string(), o.budget ? " for budget " + *o.budget : "");
  for (const auto& [paper, budget] : done) {
    EnginePaths p = paths;
    p.runs = o.archive / budget;
    analyze(p, refs.at(paper), budget, checks, out);
  }
  for (const auto& [paper, budget] : done) {
    EnginePaths p = paths;
    p.runs = o.archive / budget;
    report(p, refs.at(paper), budget, o.figures, out);
  }
  return done;
}

std::vector<std::string> reports_without_archive(const EnginePaths& paths,
                                                 const std::vector<std::pair<std::string, std::string>>& rebuilt) {
  // Budgets can share a page (short and full both write reports/<paper>.md): compare pages, not budgets.
  std::set<fs::path> written;
  for (const auto& [paper, budget] : rebuilt) written.insert(report_file(paths, paper, budget));
  std::set<std::string> left;
  for (const std::string& paper : list_papers(paths.source))
    for (const auto& b : load_paper(paths, paper).budgets) {
      const fs::path md = report_file(paths, paper, b.name);
      if (!written.count(md) && fs::exists(md)) left.insert(fs::relative(md, paths.reports).string());
    }
  return {left.begin(), left.end()};
}

}  // namespace rlrepro::replicate
