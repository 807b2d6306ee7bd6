# Stateless GPU workers: each pod takes one GPU and pulls leases from the server.
# Replicas are owned by the autoscaler of the overlay (KEDA or HPA); base runs one.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: photonfarm-worker
  labels:
    app.kubernetes.io/name: photonfarm-worker
    app.kubernetes.io/component: worker
spec:
  replicas: 1
  revisionHistoryLimit: 3
  strategy:
    # GPUs are scarce: replace pods one at a time instead of surging onto extra GPUs.
    type: RollingUpdate
    rollingUpdate:
      maxSurge: 0
      maxUnavailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: photonfarm-worker
  template:
    metadata:
      labels:
        app.kubernetes.io/name: photonfarm-worker
        app.kubernetes.io/component: worker
    spec:
      # On SIGTERM a worker finishes the pass it is in, uploads a checkpoint and exits; the
      # job is leased again and resumes from it. Allow for the longest pass + upload.
      terminationGracePeriodSeconds: 300
      automountServiceAccountToken: false
      # runtimeClassName: nvidia   # where the NVIDIA runtime is not the node's default
      nodeSelector:
        nvidia.com/gpu.present: "true"
      tolerations:
        - key: nvidia.com/gpu
          operator: Exists
          effect: NoSchedule
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: worker
          image: photonfarm-worker
          imagePullPolicy: IfNotPresent
          args:
            - worker
            - --server
            - $(PHOTONFARM_SERVER_URL)
            - --require-gpu
            - --egl-device
            - "0"
            - --checkpoint-every
            - $(PHOTONFARM_CHECKPOINT_EVERY)
            - --cache-dir
            - /cache
            - --name
            - $(POD_NAME)
          env:
            - name: POD_NAME
              valueFrom:
                fieldRef:
                  fieldPath: metadata.name
            - name: PHOTONFARM_WORKER_TOKEN
              valueFrom:
                secretKeyRef:
                  name: photonfarm-tokens
                  key: PHOTONFARM_WORKER_TOKEN
            - name: NVIDIA_DRIVER_CAPABILITIES
              value: graphics,compute,utility
          envFrom:
            - configMapRef:
                name: photonfarm-config
          resources:
            requests:
              cpu: "2"
              memory: 4Gi
            limits:
              memory: 16Gi
              nvidia.com/gpu: 1
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: cache
              mountPath: /cache
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: cache
          emptyDir:
            sizeLimit: 20Gi
        - name: tmp
          emptyDir:
            sizeLimit: 10Gi
