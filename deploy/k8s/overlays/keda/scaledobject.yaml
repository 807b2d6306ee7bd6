# Scales photonfarm-worker on outstanding work = queued jobs + jobs under a lease, so a
# worker mid-render is not scaled away just because the queue emptied. Scales to zero
# when there is none (idle GPUs are released) — KEDA's advantage over a plain HPA.
apiVersion: keda.sh/v1alpha1
kind: ScaledObject
metadata:
  name: photonfarm-worker
  namespace: photonfarm
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: photonfarm-worker
  minReplicaCount: 0
  maxReplicaCount: 16
  pollingInterval: 15
  # Wait this long with no work before going to zero.
  cooldownPeriod: 300
  advanced:
    horizontalPodAutoscalerConfig:
      behavior:
        scaleDown:
          stabilizationWindowSeconds: 300
          policies:
            - type: Pods
              value: 1
              periodSeconds: 60
  triggers:
    - type: prometheus
      metadata:
        # CHANGE-ME: your Prometheus (kube-prometheus-stack's default shown).
        serverAddress: http://prometheus-operated.monitoring.svc:9090
        query: sum(photonfarm_queue_depth{namespace="photonfarm"}) + sum(photonfarm_leases_active{namespace="photonfarm"})
        # Target jobs per worker: 1 job at a time per GPU worker, plus one waiting.
        threshold: "2"
        activationThreshold: "0"
        ignoreNullValues: "true"
