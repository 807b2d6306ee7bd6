# hadolint settings for deploy/docker/*.Dockerfile (used by deploy/validate).
failure-threshold: warning
ignored:
  # Debian stable package versions are not pinned: the images take bookworm's security
  # updates at each rebuild; pinning would break builds whenever the archive moves on.
  - DL3008
