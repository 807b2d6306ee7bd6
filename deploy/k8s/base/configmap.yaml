# Non-secret settings, read by the server and the workers as environment variables.
apiVersion: v1
kind: ConfigMap
metadata:
  name: photonfarm-config
data:
  PHOTONFARM_PORT: "8080"
  PHOTONFARM_LOG: "info"
  # One JSON object a log line (time, level, component, message, job/lease/worker ids).
  PHOTONFARM_LOG_FORMAT: "json"
  # Workers reach the server through its Service.
  PHOTONFARM_SERVER_URL: "http://photonfarm-server:8080"
  # Seconds between worker checkpoints; SIGTERM also checkpoints after the current pass.
  PHOTONFARM_CHECKPOINT_EVERY: "60"
  # Seconds a lease lives without a heartbeat before the job is queued again.
  PHOTONFARM_LEASE_SECONDS: "30"
