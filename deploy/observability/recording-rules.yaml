# Prometheus rules for photonfarm-server's /metrics (deploy/k8s scrapes it through the pod
# annotations; with the Prometheus Operator wrap this file's groups in a PrometheusRule).
# Load with `rule_files: [recording-rules.yaml]`. Names follow level:metric:operation.
# Series scraped: photonfarm_queue_depth, photonfarm_jobs{state}, photonfarm_leases_active,
# photonfarm_workers_registered, photonfarm_http_requests_total, photonfarm_upload_bytes_total.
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
