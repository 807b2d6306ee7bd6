apiVersion: v1
kind: Service
metadata:
  name: photonfarm-server
  labels:
    app.kubernetes.io/name: photonfarm-server
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: photonfarm-server
  ports:
    - name: http
      port: 8080
      targetPort: http
      protocol: TCP
---
# Governing (headless) Service of the StatefulSet: stable DNS photonfarm-server-0.photonfarm-server-headless.
apiVersion: v1
kind: Service
metadata:
  name: photonfarm-server-headless
  labels:
    app.kubernetes.io/name: photonfarm-server
spec:
  clusterIP: None
  publishNotReadyAddresses: true
  selector:
    app.kubernetes.io/name: photonfarm-server
  ports:
    - name: http
      port: 8080
      targetPort: http
