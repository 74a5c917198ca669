// The HTTP vocabulary of the server: Beast's string-bodied request and response.
#pragma once

#include <boost/beast/http.hpp>

namespace fabric::server {

namespace http = boost::beast::http;
using Request = http::request<http::string_body>;
using Response = http::response<http::string_body>;

}  // namespace fabric::server
