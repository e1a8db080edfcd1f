// GET /api/docs and GET /api/docs/{page}: the Markdown pages of docs/, which the dashboard's Help
// view renders, so that the help a user reads in the browser is the project's own docs and
// works without any network.

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "api_routes.hpp"
#include "hem/support/error.hpp"

namespace hem::server::http {
namespace {

// The page's first "# " line, or its name.
std::string title_of(const std::filesystem::path& file) {
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("# ", 0) == 0) return line.substr(2);
  }
  return file.stem().string();
}

}  // namespace

std::filesystem::path docs_folder(const std::filesystem::path& web_root) {
  // docs/ sits beside web/ in the repository, and share/hem/docs beside share/hem/web where hem
  // is installed (the container): one rule for both, no option to keep in step.
  std::error_code ec;
  const auto root = std::filesystem::weakly_canonical(web_root, ec);
  return (ec ? web_root : root).parent_path() / "docs";
}

void register_docs_routes(ApiRoutes& routes, const std::filesystem::path& web_root) {
  const auto folder = docs_folder(web_root);
  routes.add(Method::get, "/api/docs", {},
             {.summary = "the help pages (docs/ of the project)",
              .success = "{pages: [{name, title}]}",
              .error_responses = false},
             [folder](const httplib::Request&, httplib::Response& res) {
               std::vector<std::filesystem::path> pages;
               std::error_code ec;
               for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
                 if (entry.is_regular_file() && entry.path().extension() == ".md")
                   pages.push_back(entry);
               }
               std::sort(pages.begin(), pages.end());
               nlohmann::json list = nlohmann::json::array();
               for (const auto& page : pages)
                 list.push_back({{"name", page.stem().string()}, {"title", title_of(page)}});
               send_json(res, {{"pages", list}});
             });
  // Page names are lower-case words and dashes: nothing can climb out of the folder.
  routes.add(Method::get, "/api/docs/{page}", {matching("page", "[a-z0-9-]+", "model")},
             {.summary = "one help page as Markdown", .success = "text/markdown"},
             [folder](const httplib::Request& req, httplib::Response& res) {
               const auto file = folder / (req.matches[1].str() + ".md");
               std::ifstream in(file, std::ios::binary);
               if (!in) throw NotFound("no help page '" + req.matches[1].str() + "'");
               std::string text((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
               res.set_content(std::move(text), "text/markdown; charset=utf-8");
             });
}

}  // namespace hem::server::http
