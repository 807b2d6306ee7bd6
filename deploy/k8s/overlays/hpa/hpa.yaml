apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: photonfarm-worker
  namespace: photonfarm
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: photonfarm-worker
  # An HPA cannot go below 1 (scale-to-zero needs the HPAScaleToZero alpha gate): one GPU stays held.
  minReplicas: 1
  maxReplicas: 16
  metrics:
    - type: External
      external:
        metric:
          name: photonfarm_work_outstanding
          selector:
            matchLabels:
              namespace: photonfarm
        target:
          type: AverageValue
          averageValue: "2"
  behavior:
    scaleUp:
      stabilizationWindowSeconds: 0
      policies:
        - type: Pods
          value: 4
          periodSeconds: 60
    scaleDown:
      stabilizationWindowSeconds: 300
      policies:
        - type: Pods
          value: 1
          periodSeconds: 60
