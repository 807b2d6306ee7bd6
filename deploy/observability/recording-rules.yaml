# Prometheus rules for photonfarm-server's /metrics (deploy/k8s scrapes it through the pod
# annotations; with the Prometheus Operator wrap this file's groups in a PrometheusRule).
# Load with `rule_files: [recording-rules.yaml]`. Names follow level:metric:operation.
# Series scraped: photonfarm_queue_depth, photonfarm_jobs{state}, photonfarm_leases_active,
# photonfarm_workers_registered, photonfarm_http_requests_total, photonfarm_upload_bytes_total,
# photonfarm_lease_age_{oldest,mean}_seconds, photonfarm_lease_heartbeat_age_oldest_seconds,
# photonfarm_lease_seconds, photonfarm_workers{state}, photonfarm_pass_duration_seconds (a
# histogram), photonfarm_worker_{photons_per_second,pass_seconds}{worker,name}.
groups:
  - name: photonfarm.recording
    interval: 30s
    rules:
      # Jobs waiting for a worker.
      - record: namespace:photonfarm_queue_depth:sum
        expr: sum by (namespace) (photonfarm_queue_depth)
      # Work the farm still has: queued + under a lease. What the autoscalers target
      # (deploy/k8s/overlays/hpa serves it as the external metric photonfarm_work_outstanding).
      - record: photonfarm:work_outstanding
        expr: sum by (namespace) (photonfarm_queue_depth) + sum by (namespace) (photonfarm_leases_active)
      - record: namespace:photonfarm_leases_active:sum
        expr: sum by (namespace) (photonfarm_leases_active)
      # Jobs by state (queued, leased, running, done, failed, cancelled).
      - record: namespace_state:photonfarm_jobs:sum
        expr: sum by (namespace, state) (photonfarm_jobs)
      # Net change per second of each state's count over 5m (photonfarm_jobs is a gauge).
      - record: namespace_state:photonfarm_jobs:deriv5m
        expr: sum by (namespace, state) (deriv(photonfarm_jobs[5m]))
      # Jobs finished per second (done, failed) over 5m; the counts only grow, so delta/300 is a rate.
      - record: namespace:photonfarm_jobs_done:rate5m
        expr: clamp_min(sum by (namespace) (delta(photonfarm_jobs{state="done"}[5m])), 0) / 300
      - record: namespace:photonfarm_jobs_failed:rate5m
        expr: clamp_min(sum by (namespace) (delta(photonfarm_jobs{state="failed"}[5m])), 0) / 300
      # Workers that have registered with the server.
      - record: namespace:photonfarm_workers_registered:max
        expr: max by (namespace) (photonfarm_workers_registered)
      # Outstanding jobs per registered worker (> 1 for long: scale up).
      - record: namespace:photonfarm_work_per_worker:ratio
        expr: photonfarm:work_outstanding / clamp_min(namespace:photonfarm_workers_registered:max, 1)
      - record: namespace:photonfarm_http_requests:rate5m
        expr: sum by (namespace) (rate(photonfarm_http_requests_total[5m]))
      - record: namespace:photonfarm_upload_bytes:rate5m
        expr: sum by (namespace) (rate(photonfarm_upload_bytes_total[5m]))
      # The farm: leases, workers, passes (photonfarm_lease_*, photonfarm_workers{state},
      # photonfarm_pass_duration_seconds, photonfarm_worker_*).
      - record: namespace:photonfarm_lease_age_oldest_seconds:max
        expr: max by (namespace) (photonfarm_lease_age_oldest_seconds)
      - record: namespace:photonfarm_lease_age_mean_seconds:max
        expr: max by (namespace) (photonfarm_lease_age_mean_seconds)
      # Longest time since an active lease's last heartbeat; near photonfarm_lease_seconds
      # a worker is lost and its job is about to go back to the queue.
      - record: namespace:photonfarm_lease_heartbeat_age_oldest_seconds:max
        expr: max by (namespace) (photonfarm_lease_heartbeat_age_oldest_seconds)
      - record: namespace:photonfarm_lease_seconds:max
        expr: max by (namespace) (photonfarm_lease_seconds)
      # Workers busy (holding a lease), idle (long-polling) and stale (not heard from
      # within the lease time).
      - record: namespace_state:photonfarm_workers:sum
        expr: sum by (namespace, state) (photonfarm_workers)
      - record: namespace:photonfarm_pass_duration_seconds:p50_5m
        expr: histogram_quantile(0.5, sum by (namespace, le) (rate(photonfarm_pass_duration_seconds_bucket[5m])))
      - record: namespace:photonfarm_pass_duration_seconds:p95_5m
        expr: histogram_quantile(0.95, sum by (namespace, le) (rate(photonfarm_pass_duration_seconds_bucket[5m])))
      - record: namespace:photonfarm_pass_duration_seconds:mean5m
        expr: sum by (namespace) (rate(photonfarm_pass_duration_seconds_sum[5m])) / sum by (namespace) (rate(photonfarm_pass_duration_seconds_count[5m]))
      # The farm's photon throughput: the workers' last-pass rates, summed.
      - record: namespace:photonfarm_photons_per_second:sum
        expr: sum by (namespace) (photonfarm_worker_photons_per_second)
  - name: photonfarm.alerts
    rules:
      - alert: PhotonfarmQueueStuck
        expr: namespace:photonfarm_queue_depth:sum > 0 and namespace:photonfarm_leases_active:sum == 0
        for: 15m
        labels:
          severity: warning
        annotations:
          summary: "photonfarm jobs are queued but no worker holds a lease"
          description: "{{ $value }} jobs queued in {{ $labels.namespace }} for 15m with no active lease: are the workers up and given GPUs?"
      - alert: PhotonfarmJobsFailing
        expr: namespace:photonfarm_jobs_failed:rate5m > 0.05
        for: 10m
        labels:
          severity: warning
        annotations:
          summary: "photonfarm jobs are failing (more than 3 a minute)"
      - alert: PhotonfarmLeasesGoingSilent
        expr: namespace:photonfarm_lease_heartbeat_age_oldest_seconds:max > 0.5 * namespace:photonfarm_lease_seconds:max
        for: 10m
        labels:
          severity: warning
        annotations:
          summary: "photonfarm workers keep going silent mid-job"
          description: "For 10m some lease in {{ $labels.namespace }} went without a heartbeat for over half the lease time: a host or its link is failing, or passes are slower than the lease allows."
