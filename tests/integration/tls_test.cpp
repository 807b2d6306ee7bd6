// HTTPS with a self-signed certificate made by openssl in the test: a worker renders a
// job over HTTPS with --ca-cert, a client without the CA is refused by verification, a
// plain-HTTP request to the TLS port fails cleanly, and the server keeps serving.
#include "service_harness.h"

namespace pf::test {
namespace {

const std::string kToken = "tls-client-tok";

TEST(Tls, AWorkerRendersAJobOverHttpsAndPlainHttpFailsCleanly) {
    auto dir = scratchDir("tls");
    const std::string cert = (dir / "cert.pem").string(), key = (dir / "key.pem").string();
    const std::string cmd = "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=127.0.0.1 "
                            "-addext subjectAltName=IP:127.0.0.1 -keyout " + key + " -out " + cert + " > " +
                            (dir / "openssl.log").string() + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << readText(dir / "openssl.log");
    auto server = startServer(dir, {"--client-token", kToken, "--tls-cert", cert, "--tls-key", key}, {}, true);
    ASSERT_EQ(server.url.rfind("https://", 0), 0u);

    auto c = client(server.url, kToken);
    c->set_ca_cert_path(cert.c_str());
    c->enable_server_certificate_verification(true);
    const std::string scene = uploadGlb(*c, "cornell_box.glb");
    const std::string job = submit(*c, scene, tinySettings(2));
    auto worker = startWorker(server.url, dir, "w", kWorkerToken, {"--ca-cert", cert});
    EXPECT_TRUE(waitFor([&] { return jobState(*c, job) == "done"; }, 60s)) << worker->log() << server.log();
    EXPECT_EQ(c->Get(("/api/v1/jobs/" + job + "/result.png").c_str())->status, 200);

    // Without the CA the certificate is not trusted.
    auto untrusting = client(server.url, kToken);
    untrusting->enable_server_certificate_verification(true);
    auto refused = untrusting->Get("/healthz");
    EXPECT_FALSE(refused);
    EXPECT_EQ(refused.error(), httplib::Error::SSLServerVerification);

    // Plain HTTP to the TLS port: no HTTP answer, no hang, and the server is unharmed.
    const std::string plainUrl = "http://" + server.url.substr(std::string("https://").size());
    auto plain = client(plainUrl, kToken);
    plain->set_read_timeout(5, 0);
    const auto t0 = std::chrono::steady_clock::now();
    auto r = plain->Get("/healthz");
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 6s);
    EXPECT_TRUE(!r || r->status >= 400) << r->status;
    EXPECT_EQ(c->Get("/healthz")->status, 200);
    worker->terminate();
}

}  // namespace
}  // namespace pf::test
