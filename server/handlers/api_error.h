// The one error body (STYLE.md rule 10): every non-2xx answer is
//   {"error": {"code": "...", "message": "...", "details": ...}}
// Handlers throw ApiError; the route wrapper in router.cpp turns it, and anything
// else that escapes, into that body.
#pragma once

#include <stdexcept>
#include <string>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "api/error_code.h"

namespace pf::server {

using api::ErrorCode;

class ApiError : public std::runtime_error {
public:
    ApiError(int status, ErrorCode code, const std::string& message, nlohmann::json details = nullptr)
        : std::runtime_error(message), m_status(status), m_code(code), m_details(std::move(details)) {}
    int status() const { return m_status; }
    ErrorCode code() const { return m_code; }
    const nlohmann::json& details() const { return m_details; }

private:
    int m_status;
    ErrorCode m_code;
    nlohmann::json m_details;
};

nlohmann::json errorBody(ErrorCode code, const std::string& message, const nlohmann::json& details = nullptr);
void sendError(httplib::Response& res, int status, ErrorCode code, const std::string& message,
               const nlohmann::json& details = nullptr);
void sendJson(httplib::Response& res, int status, const nlohmann::json& body);

// Request helpers that answer 400 naming what is wrong.
nlohmann::json parseJsonObject(const httplib::Request& req);
// 400 unless every key of body is in allowed.
void rejectUnknownFields(const nlohmann::json& body, std::initializer_list<const char*> allowed);
int intField(const nlohmann::json& body, const char* key, int fallback, int lo, int hi);
std::string stringField(const nlohmann::json& body, const char* key, const std::string& fallback, size_t maxLength);
int queryInt(const httplib::Request& req, const char* key, int fallback, int lo, int hi);

}  // namespace pf::server
